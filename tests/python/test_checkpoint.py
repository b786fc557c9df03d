"""Checkpoint and restart: a run continued from a checkpoint repeats the uninterrupted run bit for
bit (same thread count), appending to its results folder without duplicated or missing rows,
also when the run was killed while writing a checkpoint."""
import copy
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import greenwater as gw
from greenwater import checkpoint
from greenwater.output import read_log, read_probes

CASE_2D = {
    "name": "case", "dimensions": 2, "end_time": 0.5,
    "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.1]]},
    "resolution": {"spacing": 0.025},
    "patches": {
        "tank": {"type": "solid", "geometry": "box", "min": [0.0, 0.0], "max": [0.8, 0.5]},
        "column": {"type": "free_surface", "geometry": "polyline", "points": [[0.2, -0.01], [0.2, 0.4], [-0.01, 0.4]]},
    },
    "probes": [[0.8, 0.02]], "wave_probes": [[0.5, 0.0]],
    "output": {"interval": 0.05, "checkpoint_interval": 0.1},
}

# relaxation zones: one towards an Airy wave, its elevation too (the points it makes and takes are
# in the state), one a sponge towards still water (their targets are functions of time: the
# restart rebuilds them from the case at the checkpoint's time)
CASE_2D_WAVES = {
    **copy.deepcopy(CASE_2D), "end_time": 0.6,
    "waves": {"theory": "airy", "height": 0.05, "period": 0.8, "depth": 0.4, "still_water_level": 0.4},
    "relaxation_zones": {
        "generation": {"min": [0.0, -0.1], "max": [0.3, 0.6], "outer": "-x", "target": "waves", "elevation": True},
        "absorber": {"min": [0.5, -0.1], "max": [0.8, 0.6], "outer": "+x", "target": "still", "rate": 8.0},
    },
}

CASE_3D = {
    "name": "case", "dimensions": 3, "end_time": 0.5,
    "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.1, 0.1]]},
    "resolution": {"spacing": 0.05},
    "patches": {
        "tank": {"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
        "front": {"type": "free_surface", "geometry": "quad",
                  "points": [[0.2, -0.01, -0.01], [0.2, 0.31, -0.01], [0.2, 0.31, 0.3], [0.2, -0.01, 0.3]]},
        "top": {"type": "free_surface", "geometry": "quad",
                "points": [[-0.01, -0.01, 0.3], [0.2, -0.01, 0.3], [0.2, 0.31, 0.3], [-0.01, 0.31, 0.3]]},
    },
    "probes": [[0.6, 0.15, 0.02]],
    "output": {"interval": 0.05, "checkpoint_interval": 0.05},
}


def results(folder, name="case"):
    """What a run leaves: the tables, the PVD's snapshots and each snapshot's arrays."""
    import meshio

    pvd = open(os.path.join(folder, f"{name}.pvd")).read()
    files = sorted(f for f in os.listdir(folder) if f.startswith(f"{name}_") and f.endswith(".vtu"))
    snaps = [meshio.read(os.path.join(folder, f)) for f in files]
    return {"probes": open(os.path.join(folder, "probes.csv")).read(), "log": open(os.path.join(folder, "log.csv")).read(),
            "pvd": pvd, "files": files, "points": [m.points for m in snaps],
            "data": [{k: v for k, v in m.point_data.items()} for m in snaps]}


def assert_same_results(a, b):
    assert a["probes"] == b["probes"]
    assert a["log"] == b["log"]
    assert a["pvd"] == b["pvd"]
    assert a["files"] == b["files"]
    for pa, pb, da, db in zip(a["points"], b["points"], a["data"], b["data"]):
        np.testing.assert_array_equal(pa, pb)
        assert da.keys() == db.keys()
        for k in da:
            np.testing.assert_array_equal(da[k], db[k])


@pytest.mark.parametrize("case", [CASE_2D, CASE_2D_WAVES, CASE_3D], ids=["2d", "2d_waves", "3d"])
def test_a_restart_mid_run_repeats_the_run_bit_for_bit(case, tmp_path):
    whole = tmp_path / "whole"
    sim = gw.Simulation(copy.deepcopy(case), name="case")
    sim.run(output=whole, progress=False)
    end_state = sim.state()
    names = sorted(f for f in os.listdir(whole) if f.startswith("checkpoint_"))
    assert len(names) >= 2, names
    # the results folder as the run left it, rows after the checkpoint included: the restart drops them
    again = tmp_path / "again"
    shutil.copytree(whole, again)
    restarted = gw.Simulation.restart(again / names[0])
    assert 0 < restarted.time < case["end_time"]
    assert sim.steps - restarted.steps > 25  # a Morton sort (every 25 steps) falls after the restart
    restarted.run(progress=False)
    for k in ("position", "velocity", "acceleration", "pressure", "kind"):
        np.testing.assert_array_equal(restarted.state()[k], end_state[k], err_msg=k)
    assert restarted.steps == sim.steps and restarted.time == sim.time
    assert_same_results(results(whole), results(again))
    for k, v in sim.probes.items():
        np.testing.assert_array_equal(restarted.probes[k], v)
    rows = read_log(again / "log.csv")
    assert len(rows["time"]) == sim.steps and np.all(np.diff(rows["time"]) > 0)  # no row twice, none missing


def test_a_run_killed_while_writing_a_checkpoint_continues_from_the_last_one(tmp_path):
    # the child writes checkpoints every 0.05 s and kills itself (SIGKILL) halfway through writing
    # its third; the temporary file it leaves is not a checkpoint, the second one is intact
    case_file = tmp_path / "case.json"
    case = copy.deepcopy(CASE_2D)
    case["output"]["checkpoint_interval"] = 0.05
    case_file.write_text(json.dumps(case))
    child = textwrap.dedent(f"""
        import os, signal
        import greenwater as gw
        from greenwater import checkpoint
        write, calls = checkpoint.write, []
        def dying_write(path, state, meta):
            calls.append(path)
            if len(calls) == 3:
                folder, base = os.path.split(path)
                with open(os.path.join(folder, "." + base + ".tmp"), "wb") as f:
                    f.write(state[: len(state) // 2])
                    f.flush()
                os.kill(os.getpid(), signal.SIGKILL)
            return write(path, state, meta)
        checkpoint.write = dying_write
        gw.Simulation.from_file({str(case_file)!r}).run(output={str(tmp_path / "killed")!r}, progress=False)
    """)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", child], env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == -signal.SIGKILL, r.stderr
    last = checkpoint.latest(tmp_path / "killed")
    assert last is not None and os.path.basename(last) == sorted(
        f for f in os.listdir(tmp_path / "killed") if f.startswith("checkpoint_"))[-1]
    assert any(f.endswith(".tmp") for f in os.listdir(tmp_path / "killed"))
    # continue it with the command line, and compare with an uninterrupted command-line run
    r = subprocess.run([sys.executable, "-m", "greenwater.cli", "run", str(case_file), "--restart", last, "--no-progress"],
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, "-m", "greenwater.cli", "run", str(case_file), "--no-progress", "--output",
                        str(tmp_path / "whole")], env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert_same_results(results(tmp_path / "whole"), results(tmp_path / "killed"))


def test_sigint_writes_a_last_checkpoint_and_says_how_to_continue(tmp_path):
    case_file = tmp_path / "case.json"
    case = copy.deepcopy(CASE_2D)
    case["end_time"] = 5.0
    case["output"]["checkpoint_interval"] = 10.0  # only the last one, at the interrupt
    case_file.write_text(json.dumps(case))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.Popen([sys.executable, "-m", "greenwater.cli", "run", str(case_file), "--no-progress", "--output",
                          str(tmp_path / "out")], env=env, stderr=subprocess.PIPE, text=True)
    log = tmp_path / "out" / "log.csv"
    import time
    deadline = time.time() + 120
    while time.time() < deadline and (not log.exists() or log.read_text().count("\n") < 5):
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    err = p.communicate(timeout=120)[1]
    assert p.returncode == 130, err
    last = checkpoint.latest(tmp_path / "out")
    assert last is not None and f"--restart {last}" in err, err
    sim = gw.Simulation.restart(last)
    assert sim.steps == len(read_probes(tmp_path / "out" / "probes.csv")["time"])


def test_a_changed_case_is_refused_naming_the_fields(tmp_path):
    sim = gw.Simulation(copy.deepcopy(CASE_2D), name="case")
    sim.run(until=0.12, output=tmp_path / "out", progress=False)
    path = checkpoint.latest(tmp_path / "out")
    changed = copy.deepcopy(CASE_2D)
    changed["fluid"]["viscosity"] = 1e-3
    changed["integration"] = {"time_step": {"cfl": 1.0}}
    with pytest.raises(gw.CaseError) as e:
        gw.Simulation.restart(path, case=changed)
    text = str(e.value)
    assert "fluid.viscosity" in text and "integration.time_step.cfl" in text and "end_time" in text
    # the fields a restart may change: end time, output interval, probes
    allowed = copy.deepcopy(CASE_2D)
    allowed["end_time"] = 0.2
    allowed["output"]["interval"] = 0.01
    allowed["probes"] = [[0.8, 0.02], [0.8, 0.1]]
    sim = gw.Simulation.restart(path, case=allowed)
    sim.run(progress=False)
    probes = read_probes(tmp_path / "out" / "probes.csv")
    assert list(probes) == ["time", "p0", "p1", "w0"]
    n_before = int(os.path.basename(path)[len("checkpoint_"):-len(".npz")])  # the steps before the restart
    assert np.all(np.isnan(probes["p1"][:n_before])) and np.all(np.isfinite(probes["p1"][n_before:]))
    assert np.all(np.diff(probes["time"]) > 0)


def test_a_checkpoint_of_another_kind_is_refused(tmp_path):
    sim = gw.Simulation(copy.deepcopy(CASE_2D), name="case")
    sim.run(until=0.12, output=tmp_path / "out", progress=False)
    bad = tmp_path / "checkpoint_99999.npz"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(checkpoint.CheckpointError, match="not a readable greenwater checkpoint"):
        gw.Simulation.restart(bad)
    solver_state, meta = checkpoint.read(checkpoint.latest(tmp_path / "out"))
    checkpoint.write(tmp_path / "checkpoint_00001.npz", solver_state[: len(solver_state) // 2], meta)
    with pytest.raises(checkpoint.CheckpointError, match="truncated"):
        gw.Simulation.restart(tmp_path / "checkpoint_00001.npz")
