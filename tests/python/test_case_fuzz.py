"""Mutated case files through the command line: every outcome is a run or one clear message.

Hypothesis replaces one field of a small valid 2D case (or adds an unknown one) with a value from
a set of hostile JSON values. Many such cases are set up in-process (a CaseError or a solver,
nothing else); fewer are written to a file and run with ``greenwater run`` in a subprocess with a
time limit, end to end. Accepted outcomes: exit 0 (it ran), 1 (it stopped with a message) or 2 (the
case was refused with a message). Refused outcomes: a signal (a crash), the time limit (a hang),
a Python traceback, exit 3 (an internal error), or a message that does not name a field or file.
"""
import copy
import json
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

BASE = {
    "dimensions": 2,
    "end_time": 0.002,
    "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.1]]},
    "resolution": {"spacing": 0.04},
    "patches": {
        "tank": {"type": "solid", "geometry": "box", "min": [0.0, 0.0], "max": [0.6, 0.4]},
        "column": {"type": "free_surface", "geometry": "polyline", "points": [[0.2, -0.01], [0.2, 0.3], [-0.01, 0.3]]},
    },
    "probes": [[0.6, 0.02]],
    "integration": {"time_step": {"max": 0.001}},
}

#: Hostile values: wrong types, signs, magnitudes, non-finite numbers, empty and nested containers.
VALUES = [0, -1, 1, 2, 3, 0.5, 1e300, -1e300, 1e-300, float("nan"), float("inf"), 10**30, True, False, None,
          "", "x", "auto", "fixed", [], [0], [0, 0], [0, 0, 0], [1e300, 0], [[0, 0]], [[0, 0], [0, 0]],
          {}, {"x": 1}, [[0.1, 0.1], [0.1, 0.1]]]


def paths(node, prefix=()):
    """Every field path of a JSON tree, containers included, list items as integer keys."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        yield prefix + (k,)
        yield from paths(v, prefix + (k,))


#: The base's paths, and a few fields it leaves at their defaults.
PATHS = sorted(set(paths(BASE)), key=str) + [
    ("precision",), ("device",), ("gravity",), ("pressure_solver", "solver"), ("pressure_solver", "max_error"),
    ("integration", "velocity"), ("integration", "time_step", "mode"), ("integration", "time_step", "cfl"),
    ("resolution", "compact_radius"), ("reordering", "iterations"), ("free_surface", "detect"),
    ("divergence_damping", "sound_speed"), ("patches", "tank", "rotate"), ("patches", "tank", "translate"),
    ("patches", "column", "closed"), ("domain", "min"), ("output", "interval"), ("wave_probes",), ("no_such_field",),
]


def mutated(path, value):
    raw = copy.deepcopy(BASE)
    node = raw
    for k in path[:-1]:
        if isinstance(node, dict):
            node = node.setdefault(k, {})
        elif isinstance(node, list) and isinstance(k, int) and k < len(node):
            node = node[k]
        else:
            return raw
    if isinstance(node, dict) or (isinstance(node, list) and path[-1] < len(node)):
        node[path[-1]] = value
    return raw


def run_cli(case: dict, tmp_path) -> subprocess.CompletedProcess:
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case))  # NaN / Infinity as Python's json writes them
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "greenwater.cli", "run", str(path), "--no-progress",
                           "--output", str(tmp_path / "out")], capture_output=True, text=True, timeout=60, env=env,
                          cwd=tmp_path)


def check(result: subprocess.CompletedProcess, what: str):
    err = result.stderr
    assert result.returncode in (0, 1, 2), f"{what}: exit {result.returncode}\n{err[-2000:]}"
    assert "Traceback" not in err, f"{what}: a traceback\n{err[-2000:]}"
    if result.returncode == 2:
        assert "case.json" in err, f"{what}: the message does not name the file\n{err}"


def test_the_base_case_runs(tmp_path):
    result = run_cli(BASE, tmp_path)
    assert result.returncode == 0, result.stderr


def test_huge_coordinates_are_refused_with_a_message(tmp_path):
    # a box corner at 1e300 passed the case layer and the core's ValueError escaped as a traceback
    raw = copy.deepcopy(BASE)
    raw["patches"]["tank"]["max"] = [1e300, 0.4]
    result = run_cli(raw, tmp_path)
    check(result, "tank.max 1e300")
    assert result.returncode == 2 and "patches" in result.stderr, result.stderr


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(path=st.sampled_from(PATHS), value=st.sampled_from(VALUES))
def test_a_mutated_case_sets_up_or_raises_a_case_error(path, value):
    # in-process and without stepping, so that many mutations fit: the set-up either builds the
    # solver or raises CaseError (what the CLI prints as one message); nothing else escapes
    import greenwater as gw
    try:
        sim = gw.Simulation(mutated(path, value), name="fuzz")
    except gw.CaseError as e:
        assert all(line.split(":")[0] for line in e.errors), e.errors  # every line names a field
        return
    assert sim.initial_points > 0


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(path=st.sampled_from(PATHS), value=st.sampled_from(VALUES))
def test_a_mutated_case_runs_or_is_refused_clearly(tmp_path, path, value):
    what = f"{'.'.join(map(str, path))} = {value!r}"
    try:
        result = run_cli(mutated(path, value), tmp_path)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{what}: no result within 60 s (a hang)")
    check(result, what)
