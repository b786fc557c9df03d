"""The greenwater command line as a user runs it."""

import json
import subprocess
import sys


def run(*args):
    return subprocess.run([sys.executable, "-m", "greenwater.cli", *args], capture_output=True, text=True)


def test_info_prints_the_build():
    r = run("info")
    assert r.returncode == 0
    assert "openmp" in json.loads(r.stdout)["available_backends"]


def test_unknown_commands_are_named():
    r = run("simulate")
    assert r.returncode == 2 and "unknown command 'simulate'" in r.stderr
    r = run("study", "nothing")
    assert r.returncode == 2 and "invalid choice" in r.stderr


def test_help_reaches_the_benchmark():
    r = run("bench", "poisson", "--help")
    assert r.returncode == 0 and "greenwater bench poisson" in r.stdout


def test_quick_laplacian_study_writes_its_charts(tmp_path):
    # --repeats 1: the cost study's timings are medians of 7 runs by default; one is enough to
    # write the same summary and charts (no timing is checked)
    r = run("study", "laplacians", "--quick", "--repeats", "1", "--output", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "summary.json").exists()
    assert len(list(tmp_path.glob("*.png"))) >= 3
