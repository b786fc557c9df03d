"""Moving bodies (thesis §2.8): the prescribed-motion laws against their exact kinematics, the case
fields and their errors, a tank translating with its water (Galilean invariance: the water stays
at rest relative to the tank, its load is its weight), probes that move with their patch, and the
body_NAME.csv a run writes."""
import copy
import csv
import json
import math

import numpy as np
import pytest

import greenwater as gw
from greenwater import _core
from greenwater.case import CaseError, validate_case


# ---- the laws -----------------------------------------------------------------------------------------
def test_oscillation_is_exact_with_its_derivatives():
    m = _core.PrescribedMotion2([0.3, 0.15])
    m.set_oscillation([0.05, 0.01], math.radians(4.0), 1.3, 0.2)
    w, d = 2 * math.pi / 1.3, 0.2
    for t in (0.0, 0.17, 0.9, 2.4):
        f = math.exp(-d * t) * math.sin(w * t)
        fp = math.exp(-d * t) * (w * math.cos(w * t) - d * math.sin(w * t))
        fpp = math.exp(-d * t) * ((d * d - w * w) * math.sin(w * t) - 2 * d * w * math.cos(w * t))
        s = m(t)
        np.testing.assert_allclose(s["centre"], [0.3 + 0.05 * f, 0.15 + 0.01 * f], atol=1e-14)
        np.testing.assert_allclose(s["velocity"], [0.05 * fp, 0.01 * fp], atol=1e-13)
        np.testing.assert_allclose(s["acceleration"], [0.05 * fpp, 0.01 * fpp], atol=1e-12)
        assert s["angle"] == pytest.approx(math.radians(4.0) * f, abs=1e-14)
        assert s["angular_velocity"] == pytest.approx(math.radians(4.0) * fp, abs=1e-13)


def test_velocity_table_integrates_exactly():
    m = _core.PrescribedMotion2([0.0, 0.0])
    m.set_velocity_table([0.5, 1.5, 2.0], np.array([[1.0, 0.0], [3.0, -1.0], [0.0, 0.0]]))
    # held at the first row before it: x(0.5) = 0.5; the ramp to t = 1.5 adds 2; then 0.75 to t = 2
    cases = {0.25: [0.25, 0.0], 0.5: [0.5, 0.0], 1.0: [0.5 + 0.5 * (1.0 + 2.0) / 2, -0.125],
             1.5: [2.5, -0.5], 2.0: [3.25, -0.75], 3.0: [3.25, -0.75]}
    for t, x in cases.items():
        np.testing.assert_allclose(m(t)["centre"], x, atol=1e-14, err_msg=f"t = {t}")
    np.testing.assert_allclose(m(1.0)["velocity"], [2.0, -0.5], atol=1e-14)
    np.testing.assert_allclose(m(1.0)["acceleration"], [2.0, -1.0], atol=1e-14)


def test_motion_table_passes_through_its_rows_with_a_continuous_velocity():
    m = _core.PrescribedMotion2([0.0, 0.0])
    t = np.linspace(0, 2, 21)
    m.set_motion_table(t.tolist(), np.c_[np.sin(t), np.zeros_like(t)], 0.1 * t ** 2)
    for tk in t[1:-1]:
        assert m(tk)["centre"][0] == pytest.approx(math.sin(tk), abs=1e-14)
        left, right = m(tk - 1e-9)["velocity"][0], m(tk + 1e-9)["velocity"][0]
        assert left == pytest.approx(right, abs=1e-6)
        assert m(tk)["velocity"][0] == pytest.approx(math.cos(tk), abs=2e-3)  # central differences
    assert m(1.05)["angle"] == pytest.approx(0.1 * 1.05 ** 2, abs=1e-4)


def test_3d_angular_velocity_about_a_fixed_axis_is_a_rotation_about_it():
    m = _core.PrescribedMotion3([0.0, 0.0, 0.0])
    m.set_angular_velocity_table([0.0], np.array([[0.0, 0.0, 2.0]]))
    R = np.asarray(m(0.6)["rotation"])
    c, s = math.cos(1.2), math.sin(1.2)
    np.testing.assert_allclose(R, [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-12)


# ---- the case fields ------------------------------------------------------------------------------------
def tank_case(spacing=0.02, **tank):
    return {"dimensions": 2, "end_time": 0.2,
            "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.3, 0.05]]},
            "resolution": {"spacing": spacing},
            "patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [0.6, 0.3], **tank},
                        "water": {"type": "free_surface", "geometry": "polyline",
                                  "points": [[-0.01, 0.12], [0.61, 0.12]]}}}


def errors_of(raw, **kw):
    with pytest.raises(CaseError) as e:
        validate_case(raw, **kw)
    return e.value.errors


def test_a_patch_with_a_motion_is_a_body_and_its_probes_are_named_after_it():
    c = validate_case(tank_case(oscillation={"period": 1.5, "direction": [0.05, 0]}, probes=[[0, 0.1]]))
    assert list(c["bodies"]) == ["tank"] and c["bodies"]["tank"]["patches"] == ["tank"]
    assert c["bodies"]["tank"]["oscillation"] == {"period": 1.5, "direction": [0.05, 0.0], "axis": 0.0, "damping": 0.0}
    assert c["probe_names"] == ["tank.p0"] and c["probe_patches"] == ["tank"]


def test_bad_motions_name_the_field():
    raw = tank_case(oscillation={"direction": [0.05, 0]})
    raw["patches"]["water"]["velocity"] = [[0, [1, 0]]]
    errors = errors_of(raw)
    assert any(e.startswith("patches.tank.oscillation.period: required") for e in errors), errors
    assert any(e.startswith("patches.water.velocity: only solid patches have motion") for e in errors), errors
    errors = errors_of(tank_case(velocity=[[0, [1, 0]], [0, [2, 0]]]))
    assert any(e.startswith("patches.tank.velocity[1][0]: times must increase") for e in errors), errors
    errors = errors_of(tank_case(body="box"))
    assert any("body 'box' has no motion" in e for e in errors), errors
    raw = tank_case(body="box", velocity=[[0, [1, 0]]])
    raw["patches"]["lid"] = {"type": "solid", "geometry": "polyline", "points": [[0, 0.3], [0.6, 0.3]],
                             "body": "box", "oscillation": {"period": 1.0}}
    errors = errors_of(raw)
    assert any("already has its motion from patch 'tank'" in e for e in errors), errors
    errors = errors_of(tank_case(motion={"file": "no_such.csv"}))
    assert any(e.startswith("patches.tank.motion.file: cannot read") for e in errors), errors


def test_motion_table_from_a_csv(tmp_path):
    (tmp_path / "motion.csv").write_text("time,x,y,angle\n0,0.1,0,0\n1,0.2,0,10\n2,0.1,0,0\n")
    c = validate_case(tank_case(motion={"file": "motion.csv"}), base_dir=tmp_path)
    table = c["bodies"]["tank"]["motion"]
    assert table["time"] == [0.0, 1.0, 2.0] and table["displacement"][1] == [0.2, 0.0]
    assert table["angle"][1][0] == pytest.approx(math.radians(10))
    sim = gw.Simulation(tank_case(motion={"file": "motion.csv"}), base_dir=tmp_path)
    assert sim.bodies["tank"].position.tolist() == pytest.approx([0.3, 0.15])  # relative to t = 0


# ---- the flow with a moving tank -------------------------------------------------------------------------
def test_a_tank_translating_with_its_water_keeps_it_at_rest_relative_to_it(tmp_path):
    raw = tank_case(velocity=[[0, [0.3, 0.0]]], probes=[[0.0, 0.05]])
    raw["fluid"]["initial_velocity"] = [0.3, 0.0]
    sim = gw.Simulation(raw)
    sim.run(until=0.3, output=tmp_path, progress=False)
    tank = sim.bodies["tank"]
    assert tank.position[0] == pytest.approx(0.3 + 0.3 * sim.time, rel=1e-12)
    u = sim.velocities
    assert np.abs(u - [0.3, 0.0]).max() < 5e-3
    weight = 1000 * 9.81 * 0.6 * 0.12
    assert tank.force[1] == pytest.approx(-weight, rel=0.01)
    assert abs(tank.force[0]) < 0.01 * weight
    # the probe on the left wall moved with it and reads the hydrostatic pressure 70 mm down
    assert sim.probe_points()[0].tolist() == pytest.approx([0.3 * sim.time, 0.05])
    assert sim.probes["tank.p0"][-1] == pytest.approx(1000 * 9.81 * 0.07, rel=0.05)
    with open(tmp_path / "body_tank.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time", "x", "y", "angle", "u", "v", "omega", "Fx", "Fy", "Mz"]
    assert len(rows) == sim.steps + 1 and float(rows[-1][4]) == pytest.approx(0.3)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["bodies"]["tank"]["Fy"] == pytest.approx(-weight, rel=0.01)
    assert (tmp_path / "events.csv").exists()


def test_a_python_law_drives_a_body(tmp_path):
    sim = gw.Simulation(tank_case(velocity=[[0, [0.0, 0.0]]]))
    calls = []

    def law(t):
        calls.append(t)
        return {"centre": [0.3 + 0.1 * t, 0.15], "velocity": [0.1, 0.0]}

    sim.bodies["tank"].set_motion(law)
    sim.run(until=0.05, progress=False)
    assert calls and calls[-1] == pytest.approx(sim.time)
    assert sim.bodies["tank"].position[0] == pytest.approx(0.3 + 0.1 * sim.time)


def test_a_checkpoint_restores_a_moving_tank(tmp_path):
    raw = tank_case(oscillation={"period": 1.0, "direction": [0.02, 0.0]})
    a = gw.Simulation(copy.deepcopy(raw))
    a.run(until=0.1, output=tmp_path / "a", progress=False, checkpoint_every=0.05)
    b = gw.Simulation.restart(a.last_checkpoint)
    assert 0 < b.time <= a.time
    # a prescribed body is placed by its law at the checkpoint's time
    assert b.bodies["tank"].position.tolist() == pytest.approx([0.3 + 0.02 * math.sin(2 * math.pi * b.time), 0.15])
    b.run(until=0.15, progress=False)
    a.run(until=0.15, progress=False)
    np.testing.assert_array_equal(a.positions, b.positions)  # bit for bit


# ---- load statistics ------------------------------------------------------------------------------------
def test_impulse_per_period_of_a_sine_on_a_mean():
    from greenwater.statistics import impulse_per_period

    t = np.linspace(0, 10, 20001)
    p = 200 + 500 * np.sin(2 * math.pi * t / 1.5 + 0.3)
    r = impulse_per_period(t, p, 1.5, start=1.0)
    assert r["periods"] == 6 and r["mean"] == pytest.approx(300.0, rel=1e-6) and r["std"] < 1e-6


def test_events_of_separate_pulses():
    from greenwater.statistics import events

    t = np.linspace(0, 3, 30001)
    p = np.zeros_like(t)
    for t0, peak in ((0.5, 1000.0), (1.5, 600.0)):
        p += peak * np.clip(1 - np.abs(t - t0) / 0.01, 0, None)  # triangles 20 ms wide
    ev = events(t, p, name="p0")
    assert [e["series"] for e in ev] == ["p0", "p0"]
    assert [e["peak"] for e in ev] == pytest.approx([1000.0, 600.0])
    assert [e["peak_time"] for e in ev] == pytest.approx([0.5, 1.5], abs=1e-4)
    # threshold 20 % of 1000: the first pulse is above it for 8 ms on either side of its peak
    assert ev[0]["rise_time"] == pytest.approx(0.008, abs=2e-4) and ev[0]["duration"] == pytest.approx(0.016, abs=3e-4)
    # the integral over the event: the triangle's area less its tails below the threshold
    assert ev[0]["impulse"] == pytest.approx(1000 * 0.01 * (1 - 0.2 ** 2), rel=0.005)
    assert events(t, p, threshold=800.0)[0]["peak"] == pytest.approx(1000.0) and len(events(t, p, threshold=800.0)) == 1


def test_kishiev_sloshing_runs_at_a_coarse_spacing(tmp_path):
    # greenwater validate sloshing --quick: H = 120 mm at 10 mm for three periods (the full case at
    # 5 mm is in cases/kishiev_sloshing_2d/README.md)
    from greenwater.validation.cases import sloshing

    (rec,) = sloshing(tmp_path, spacing=0.01, until={"case_h120.json": 4.5}, files=("case_h120.json",))
    assert rec["stopped"] is None and rec["periods_averaged"] >= 1
    assert abs(rec["impulse_deviation"]) < 0.5  # 636 against 479 Pa s measured at this spacing
    assert rec["volume_drift_max"] < 0.05
    assert (tmp_path / "kishiev_sloshing_pressure.png").exists()


def test_the_appendix_j_file_runs_unchanged_on_the_cpu(tmp_path, capsys):
    # cases/lng_tank_2d/appendix_j.json: the thesis's example input with an end time; "device":
    # "gpu" gives a one-line warning and the run goes on on the CPU
    from pathlib import Path

    from greenwater.cli import main

    case = Path(__file__).resolve().parents[2] / "cases" / "lng_tank_2d" / "appendix_j.json"
    assert main(["run", str(case), "--until", "0.02", "--output", str(tmp_path), "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert 'greenwater: warning: device "gpu": the flow solver runs on the CPU' in err
    assert "UserWarning" not in err
    with open(tmp_path / "probes.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time", "tank.p0"] and float(rows[-1][1]) > 0
    assert (tmp_path / "body_tank.csv").exists()


def test_the_lng_tank_impulse_at_a_coarse_spacing(tmp_path):
    # greenwater validate lng_tank --quick: case.json (the defaults) at 20 mm for two periods
    # (3 800 points, about 27 s); measured 8834 Pa s over the second period against the
    # experiment's 9668 after 15 s (table 5.3; over 30 s at 20 mm 9519 Pa s, -1.5 %; 10 mm for
    # 30 s, the defaults and appendix J's file, is `validate lng_tank`)
    from greenwater.validation.cases import lng_tank

    rec = lng_tank(tmp_path, spacing=0.02, until=6.5)
    assert rec["stopped"] is None and rec["periods_averaged"] == 1
    assert abs(rec["impulse_deviation"]) < 0.3
    assert rec["solves_at_iteration_cap"] == 0
    assert rec["volume_drift_max"] < 0.02
    assert (tmp_path / "lng_tank_pressure.png").exists()


def test_sudden_stop_runs_at_a_coarse_spacing(tmp_path):
    # greenwater validate sudden_stop --quick: the container accelerated, stopped at 1.98 s; the
    # surge after the stop runs up the front wall (the roof is at 175 mm)
    from greenwater.validation.cases import sudden_stop

    rec = sudden_stop(tmp_path, spacing=0.01)
    assert rec["stopped"] is None and rec["snapshots"] == 7
    assert 0.12 < rec["runup_front_wall_m"] <= 0.175 + 1e-9
    assert rec["volume_drift_max"] < 0.08
    assert (tmp_path / "sudden_stop_snapshots.png").exists()


def test_a_body_force_replaces_gravity(tmp_path):
    # a tank in its own frame takes g - a_tank: here twice gravity, so the hydrostatic pressure doubles
    sim = gw.Simulation(tank_case(probes=[[0.3, 0.02]]))
    sim.run(until=0.1, progress=False)
    p1 = sim.probes["tank.p0"][-1]
    sim.set_body_force([0.0, -2 * 9.81])
    sim.run(until=0.6, progress=False)
    assert sim.probes["tank.p0"][-1] == pytest.approx(2 * p1, rel=0.05)
    with pytest.raises(ValueError, match="2 finite components"):
        sim.set_body_force([0.0, -9.81, 0.0])


def test_a_translating_tank_in_its_own_frame_gives_the_moving_walls_loads():
    # frame "body": the walls stay put and the water feels g - a_tank; the sensor's impulse per
    # period agrees with the moving walls' (research/tank_frame.py: within 5 % at 10 mm)
    from greenwater.statistics import impulse_per_period

    out = {}
    for frame in ("inertial", "body"):
        raw = json.loads((__import__("pathlib").Path(__file__).resolve().parents[2] / "cases" / "kishiev_sloshing_2d"
                          / "case_h120.json").read_text())
        raw["resolution"]["spacing"] = 0.01
        raw["patches"]["tank"]["frame"] = frame
        sim = gw.Simulation(raw)
        sim.run(until=1.5, progress=False)  # one period
        p = sim.probes
        out[frame] = impulse_per_period(p["time"], p["tank.p0"], 1.5, 0.0)["impulses"]
        tank = sim.bodies["tank"]
        assert tank.position[0] == pytest.approx(0.3 + 0.05 * math.sin(2 * math.pi * sim.time / 1.5), abs=1e-9)
    assert out["body"] == pytest.approx(out["inertial"], rel=0.1)
    raw = tank_case(oscillation={"period": 1.0, "direction": [0.05, 0], "axis": 2.0}, frame="body")
    assert any('"body" takes a body that only translates' in e for e in errors_of(raw))


def test_auto_sound_speed_follows_the_fastest_body():
    # c_S "auto" = max(20 sqrt(g H), 20 U_body): a tank swayed at 2 m/s peak over 12 cm of water
    slow = gw.Simulation(tank_case())
    assert slow.sound_speed == pytest.approx(20 * math.sqrt(9.81 * 0.12), rel=0.1) and slow.body_speed == 0
    fast = gw.Simulation(tank_case(oscillation={"period": 0.5, "direction": [2.0 * 0.5 / (2 * math.pi), 0.0]}))
    assert fast.body_speed == pytest.approx(2.0, rel=1e-3)
    assert fast.sound_speed == pytest.approx(40.0, rel=1e-3)
    # a rotation: the wall point farthest from the centre, |omega| r
    turn = gw.Simulation(tank_case(angular_velocity=[[0.0, 4.0]]))
    assert turn.body_speed == pytest.approx(4.0 * math.hypot(0.3, 0.15), rel=1e-6)
    # an explicit value is kept
    raw = tank_case(oscillation={"period": 0.5, "direction": [0.16, 0.0]})
    raw["divergence_damping"] = {"sound_speed": 5.0}
    assert gw.Simulation(raw).sound_speed == 5.0


def test_a_rotating_closed_tank_keeps_its_water_in_solid_body_rotation():
    # no gravity, no free surface: water in solid-body rotation with its spinning tank stays so
    # (the rigid velocity and acceleration of turning walls, 2.54-2.55); the same water in a tank
    # at rest spins down at the walls
    w, c = 1.0, np.array([0.2, 0.2])

    def run(turning):
        case = {"dimensions": 2, "gravity": [0.0, 0.0], "resolution": {"spacing": 0.02},
                "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.2, 0.2]]},
                "free_surface": {"detect": False},
                "patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [0.4, 0.4]}}}
        if turning:
            case["patches"]["tank"]["angular_velocity"] = [[0.0, w]]
        sim = gw.Simulation(case)
        r = sim.positions - c
        sim.set_velocities(np.c_[-w * r[:, 1], w * r[:, 0]])
        sim.run(until=0.3, progress=False)
        r = sim.positions - c
        e = np.linalg.norm(sim.velocities - np.c_[-w * r[:, 1], w * r[:, 0]], axis=1)
        return float(np.sqrt(np.mean(e ** 2))), sim

    turning, sim = run(True)
    at_rest, _ = run(False)
    assert sim.bodies["tank"].angle == pytest.approx(0.3)
    assert turning < 0.05 * w * 0.2  # 5 % of the speed 0.2 m from the axis; measured 0.0064 m/s (0.0045 at 10 mm)
    assert turning < 0.5 * at_rest   # measured 0.0505 m/s
