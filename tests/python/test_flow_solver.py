"""The flow solver end to end (issue 4), at coarse resolutions: still water, dam break, cavity,
Lobovsky, determinism, the CLI and the Python API. Full resolutions: ``greenwater validate all``
(or ``pytest -m validation``)."""

import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import greenwater as gw
from greenwater.output import read_log, read_probes
from greenwater.validation import cases

ROOT = Path(__file__).resolve().parents[2]


def still_case(spacing=0.05):
    c = cases.load("still_water_2d")
    c["resolution"]["spacing"] = spacing
    return c


def test_still_water_2d_hydrostatic(tmp_path):
    rec = cases.still_water(tmp_path, 2, spacing=0.025, until=2.0)
    # The targets at Delta = H/20 after 2 s: pressure within 1 % of rho g h, spurious speed
    # below 1 % of sqrt(g H), volume within 0.5 % (measured 0.01 %, 0.00 %, 0.00 %: every row of
    # the pressure equation is exact for the hydrostatic field, see docs/decisions/005-exact-hydrostatics.md)
    assert rec["pressure_error_max"] < 0.01
    assert rec["spurious_speed_over_sqrt_gH"] < 0.01
    assert rec["volume_drift_max"] < 0.005
    assert rec["points_removed"] == 0
    assert (tmp_path / "still_water_2d.png").stat().st_size > 0


def test_still_water_3d_hydrostatic(tmp_path):
    # The same targets in the 3D tank, Delta = 25 mm (H/12, 3072 points), 2 s. Measured with the
    # symplectic default (docs/decisions/020-symplectic-time-integration.md): the surface settles by
    # 1.5 mm (Delta/16) as the wall layers pack, so the pressure is 1.03 % under rho g h of the
    # initial depth and 0.014 % off that of the measured surface; spurious speed 0.5 %, volume 0.03 %.
    rec = cases.still_water(tmp_path, 3, spacing=0.025, until=2.0)
    assert rec["pressure_error_vs_measured_surface_max"] < 0.01
    assert rec["surface_settlement_m"] < 0.025 / 10
    assert rec["pressure_error_max"] < 0.015
    assert rec["spurious_speed_over_sqrt_gH"] < 0.01
    assert rec["volume_drift_max"] < 0.005
    assert rec["points_removed"] == 0


def test_dam_break_surge_front(tmp_path):
    coarse, fine = cases.dam_break(tmp_path, ratios=(10, 20))
    # Against the converged interFoam front and residual height (320^2 cells, T = 0.4-2.8,
    # cases/dam_break_2d/reference/README.md): measured at a/Delta = 20 (800 points) 0.061 and
    # 0.038. The bounds fail for a solver that drags the flow: with the PBD velocity take-back
    # (reordering.velocity "take_back", no density source) the same run is 0.28 and 0.32 off.
    assert fine["rms_Z_converged"] < 0.08 and fine["rms_H_converged"] < 0.06
    assert fine["rms_Z_converged"] < coarse["rms_Z_converged"]  # measured 0.151 at a/Delta = 10
    # The experiments' gates delay their fronts: the converged front itself is 0.30 (Martin &
    # Moyce) and 0.32 (Koshizuka & Oka) rms off them up to T = 3, this run 0.23 and 0.28.
    assert fine["rms_Z_martin_moyce"] < 0.35 and fine["rms_Z_koshizuka_oka"] < 0.35
    assert (tmp_path / "dam_break_2d_surge_front.png").exists()
    assert (tmp_path / "dam_break_2d_residual_height.png").exists()


def test_amg_preconditioner_gives_the_jacobi_pressure_in_fewer_iterations():
    # the dam break at a / Delta = 40 (3200 points): each preconditioner's Krylov solve stops at a
    # relative residual of 1e-6, so the pressures agree to about that; a V-cycle per application
    # needs about 10 iterations where the diagonal needs 80-120 (measured)
    runs = {}
    for pc in ("jacobi", "amg"):
        c = cases.load("dam_break_2d")
        c["resolution"]["spacing"] = 0.146 / 40
        c["pressure_solver"] = {"preconditioner": pc}
        sim = gw.Simulation(c)
        rows = [sim.step() for _ in range(4)]
        runs[pc] = (np.asarray(sim.pressures).copy(), [r["iterations"] for r in rows])
    (pj, ij), (pa, ia) = runs["jacobi"], runs["amg"]
    assert np.abs(pa - pj).max() < 1e-4 * np.abs(pj).max()
    assert max(ia) * 4 < min(ij)


def _lobovsky_noise_and_index(spacing: float, seed: int) -> tuple:
    """Sensor 1's impact noise (rms off a 2 ms running mean over 0.43-0.50 s) and oscillation
    index (0.35-0.6 s) of one Lobovsky 2D run, the initial velocity perturbed by 1e-4 m/s (seed)."""
    from greenwater.validation import compare
    case = cases.load("lobovsky_2d")
    case["resolution"]["spacing"] = spacing
    sim = gw.Simulation(case, name="lobovsky_ensemble")
    u = np.zeros_like(np.asarray(sim.positions))
    if seed:
        u += np.random.default_rng(seed).normal(0.0, 1e-4, u.shape)
    sim.set_velocities(u)
    sim.run(until=0.6, progress=False)
    t, p = np.asarray(sim.probes["time"]), np.asarray(sim.probes["p0"])
    return compare.signal_noise(t, p, (0.43, 0.5)), compare.oscillation_index(t, p, (0.35, 0.6))


def test_lobovsky_2d_coarse_impact(tmp_path):
    # Delta = 10 mm (1800 points, 5 s a run). With the defaults (symplectic Euler, c_S = 20 sqrt(g H),
    # kappa = 0.01; docs/decisions/025-sound-speed-mach-0.1.md), 5 runs differing by 1e-4 m/s of
    # initial velocity: impulse 382 Pa s (experiment 647), arrival 0.4445 s (0.4367-0.4528;
    # experiment 0.4276), impact noise 72 Pa (48-503) and oscillation index 3.5. The flow is
    # chaotic at impact: the runs that arrive earliest carry the sharpest peaks (8.4 kPa; the
    # experiment 9.0) and the largest noise, so noise and index are bounded on the median of the
    # 5 runs. Without the quasi-compressible rows (divergence_damping.sound_speed 0) the median noise
    # is 111 Pa and the index 5.3, and with the thesis's lambda_B = 1 the signal flips every step.
    # With the PBD velocity take-back the PBD stops the front instead of the pressure: impulse
    # 8 Pa s, no impact. Arrival is the first rise through a quarter of the experimental peak; the
    # experiment's gate is lifted rather than removed at once.
    rec = cases.lobovsky(tmp_path, 2, spacing=0.01, until=0.6)
    assert abs(rec["sensor1_t_impact_s"] - rec["sensor1_t_impact_experiment_s"]) < 0.045
    assert 0.25 < rec["sensor1_peak_Pa"] / rec["sensor1_peak_experiment_Pa"] < 2.0
    assert 0.5 < rec["sensor1_impulse_Pa_s"] / rec["sensor1_impulse_experiment_Pa_s"] < 1.2
    assert (tmp_path / "lobovsky_2d_sensor1.png").exists()
    runs = [(rec["sensor1_noise_Pa"], rec["sensor1_oscillation_index"])]
    runs += [_lobovsky_noise_and_index(0.01, seed) for seed in range(1, 5)]
    noise, index = np.median(np.array(runs), axis=0)
    assert noise < 0.01 * rec["sensor1_peak_experiment_Pa"]
    assert index < 4.0


def test_cavity_coarse(tmp_path):
    # the all-Neumann (singular) pressure equation of a confined flow: 20^2 points to t = 10 s
    # (most of the spin-up) within 0.2 rms of Ghia's steady profiles (50^2 to 30 s,
    # `greenwater validate cavity`: 0.034 and 0.056)
    (rec,) = cases.cavity(tmp_path, resolutions=(20,), until=10.0)
    assert rec["rms_u"] < 0.2 and rec["rms_v"] < 0.2  # measured 0.11 and 0.11
    assert (tmp_path / "cavity_re400_profiles.png").exists()


def test_determinism(tmp_path):
    rec = cases.determinism(tmp_path, until=0.05)
    assert rec["identical"]


def test_determinism_with_amg(tmp_path):
    # the AMG set-up (aggregation in order, products row by row) is as thread-independent as the rest;
    # a/Δ = 48: 4608 points, above the size from which loops run in parallel (4096)
    rec = cases.determinism(tmp_path, until=0.02, preconditioner="amg", ratio=48)
    assert rec["identical"] and rec["steps"] > 3


def test_cli_run_writes_results(tmp_path):
    case = still_case(0.05)
    case["end_time"] = 0.2
    path = tmp_path / "still.json"
    path.write_text(json.dumps(case))
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "greenwater.cli", "run", str(path), "--output", str(out), "--no-progress"],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    probes = read_probes(out / "probes.csv")
    assert list(probes) == ["time", "p0", "p1", "w0"]
    assert probes["time"][-1] == pytest.approx(0.2)
    log = read_log(out / "log.csv")
    for k in ("time", "dt", "fluid_points", "iterations", "residual", "volume", "kinetic_energy"):
        assert k in log
    summary = json.loads((out / "summary.json").read_text())
    assert summary["finished"] and summary["steps"] == len(log["time"])
    for k in ("wall_time", "points", "point_steps_per_second", "phase_times", "volume_drift", "points_removed"):
        assert k in summary
    files = [d.get("file") for d in ET.parse(out / "still.pvd").getroot().iter("DataSet")]
    assert len(files) >= 2 and all((out / f).exists() for f in files)
    import meshio

    m = meshio.read(out / files[-1])
    assert {"velocity", "pressure", "kind"} <= set(m.point_data)


def test_cli_reports_bad_case(tmp_path):
    case = still_case()
    case["fluid"]["density"] = -1
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(case))
    r = subprocess.run([sys.executable, "-m", "greenwater.cli", "run", str(path)], capture_output=True, text=True)
    assert r.returncode == 2 and "fluid.density" in r.stderr


def test_flood_point_outside_is_an_error():
    case = still_case()
    case["patches"]["tank"] = {"type": "solid", "geometry": "polyline", "points": [[0, 0], [1, 0]]}
    with pytest.raises(gw.CaseError, match="flood_points"):
        gw.Simulation(case, name="open")


def test_python_api_probes_during_run():
    sim = gw.Simulation(still_case(), name="api")
    seen = []
    sim.run(until=0.1, callback=lambda s, row: seen.append(len(s.probes["p0"])))
    assert seen == list(range(2, len(seen) + 2))  # the series grows by one sample per step
    assert sim.positions.shape == (sim.initial_points, 2) and sim.pressures.shape == (sim.initial_points,)
    assert sim.time == pytest.approx(0.1)
    assert set(sim.phase_times()) >= {"neighbours", "krylov", "pbd", "output"}


def test_interrupted_run_keeps_output(tmp_path):
    sim = gw.Simulation(still_case(), name="stop")

    def stop(s, row):
        if s.steps == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sim.run(until=1.0, output=tmp_path, callback=stop)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["finished"] is False and summary["steps"] == 3
    assert len(read_log(tmp_path / "log.csv")["time"]) == 3


@pytest.mark.validation
def test_validation_full_cases(tmp_path):
    from greenwater.validation.cases import main

    assert main(["all", "--output", str(tmp_path)]) == 0


def test_stl_tank_gives_the_box_tank(tmp_path):
    """A tank read from an STL file (trimesh) fills and runs exactly like the same box primitive."""
    import trimesh

    mesh = trimesh.creation.box(extents=[0.4, 0.4, 0.6])
    mesh.apply_translation([0.2, 0.2, 0.3])
    mesh.export(tmp_path / "tank.stl")
    box = cases.load("still_water_3d")
    box["resolution"]["spacing"] = 0.1
    stl = json.loads(json.dumps(box))
    stl["patches"]["tank"] = {"type": "solid", "geometry": "mesh", "file": "tank.stl"}
    a = gw.Simulation(box, name="box", base_dir=str(tmp_path))
    b = gw.Simulation(stl, name="stl", base_dir=str(tmp_path))
    assert a.initial_points == b.initial_points == 4 * 4 * 3
    for _ in range(3):
        ra, rb = a.step(), b.step()
    assert ra["boundary_points"] == rb["boundary_points"]
    assert np.allclose(a.positions, b.positions, atol=1e-9)


def test_readme_python_example(tmp_path):
    sim = gw.Simulation(dimensions=2, end_time=0.05,
                        fluid={"density": 1000, "viscosity": 1e-6, "flood_points": [[0.5, 0.25]]},
                        resolution={"spacing": 0.05},
                        patches={"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [1, 1]},
                                 "water": {"type": "free_surface", "geometry": "polyline",
                                           "points": [[-0.1, 0.5], [1.1, 0.5]]}},
                        probes=[[0.5, 0.1]])
    summary = sim.run(output=tmp_path / "tank")
    assert summary["finished"] and len(sim.probes["p0"]) == sim.steps + 1


def test_set_velocities_imposes_a_field():
    import greenwater as gw

    case = cases.load("still_water_2d")
    case["resolution"]["spacing"] = 0.1
    sim = gw.Simulation(case, name="u0")
    x = sim.positions
    u = np.c_[0.01 * np.sin(np.pi * x[:, 0]), np.zeros(len(x))]
    sim.set_velocities(u)
    assert np.allclose(sim.velocities, u)
    with pytest.raises(ValueError, match="one velocity per fluid point"):
        sim.set_velocities(u[:-1])
    sim.run(max_steps=2, progress=False)
    assert np.all(np.isfinite(sim.velocities))
