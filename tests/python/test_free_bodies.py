"""Free rigid bodies (greenwater/solver/free_body.hpp, greenwater.bodies): mass properties from
the geometry, the case fields and their errors, free fall, floor contact, the loads over the
real geometry against the point sum, the wedge entry at a coarse resolution, and a restart that
continues a free body bit for bit."""
import copy
import math
import os
import shutil

import numpy as np
import pytest

import greenwater as gw
from greenwater.bodies import mass_properties
from greenwater.case import CaseError, validate_case
from greenwater.validation import cases


def tank(**box):
    """A 2D tank 1.2 m x 0.6 m, water 0.3 m deep, and a box body given by ``box`` fields."""
    body = {"type": "solid", "geometry": "box", "min": [0.44, 0.30], "max": [0.76, 0.46], **box}
    return {
        "name": "box", "dimensions": 2, "end_time": 0.2,
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.1]]},
        "resolution": {"spacing": 0.04},
        "patches": {
            "tank": {"type": "solid", "geometry": "box", "min": [0.0, 0.0], "max": [1.2, 0.6]},
            "water": {"type": "free_surface", "geometry": "polyline", "points": [[-0.01, 0.3], [1.21, 0.3]]},
            "box": body,
        },
    }


def errors_of(raw):
    with pytest.raises(CaseError) as info:
        validate_case(raw)
    return info.value.errors


def test_mass_properties_of_closed_patches_are_exact():
    box = {"type": "solid", "geometry": "box", "min": [1.0, 2.0], "max": [1.4, 2.2]}
    m = mass_properties([(box, 2)], 2)
    assert m["volume"] == pytest.approx(0.08)
    assert m["centroid"] == pytest.approx([1.2, 2.1])
    assert m["inertia"] == pytest.approx(0.08 * (0.4 ** 2 + 0.2 ** 2) / 12)
    # a triangle listed clockwise: the same answers as counter-clockwise; centroid at a third of the height
    tri = {"type": "solid", "geometry": "polyline", "closed": True, "points": [[0, 0], [-1, 1], [1, 1]]}
    m = mass_properties([(tri, 2)], 2)
    assert m["volume"] == pytest.approx(1.0) and m["centroid"] == pytest.approx([0.0, 2 / 3])
    # 3D: a box 1 x 2 x 3 m, moved and turned about z by 90 degrees
    b3 = {"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [1, 2, 3], "translate": [5, 0, 0],
          "rotate": {"axis": [0, 0, 1], "angle": 90}}
    m = mass_properties([(b3, 3)], 3)
    assert m["volume"] == pytest.approx(6.0)
    assert m["centroid"] == pytest.approx([5 - 1.0, 0.5, 1.5])
    # about the centroid: the body's x axis (1 m) now lies along y
    assert np.diag(m["inertia"]) == pytest.approx([6 * (1 + 9) / 12, 6 * (4 + 9) / 12, 6 * (1 + 4) / 12])
    with pytest.raises(ValueError, match="closed"):
        mass_properties([({"type": "solid", "geometry": "polyline", "points": [[0, 0], [1, 0]]}, 2)], 2)


def test_the_case_names_the_free_body_fields_it_refuses():
    assert validate_case(tank(density=500))["bodies"]["box"]["free"] == "box"
    assert any("mass or density, not both" in e for e in errors_of(tank(density=500, mass=20)))
    assert any("prescribed motion" in e for e in errors_of(tank(density=500, velocity=[[0, [0, 0]]])))
    assert any("patches.box.degrees_of_freedom" in e and "'y'" in e for e in errors_of(tank(density=500, degrees_of_freedom=["heave"])))
    assert any("patches.box.mass" in e and "> 0" in e for e in errors_of(tank(mass=-1)))
    assert any("patches.box.loads" in e for e in errors_of(tank(density=500, loads="pressure")))
    assert any("patches.box.added_mass" in e for e in errors_of(tank(density=500, added_mass="some")))
    raw = tank(density=500)
    raw["dimensions"] = 3
    raw["patches"]["box"].update(min=[0.4, 0.0, 0.3], max=[0.8, 0.2, 0.46], inertia=[[1, 2, 0], [2, 1, 0], [0, 0, 1]])
    assert any("positive definite" in e for e in errors_of(raw))
    # an open polyline has no volume to give the mass from: the error names the patch and the fix
    raw = tank()
    raw["patches"]["box"] = {"type": "solid", "geometry": "polyline", "points": [[0.5, 0.4], [0.7, 0.4]], "density": 500}
    with pytest.raises(CaseError, match="patches.box:.*closed.*give mass"):
        gw.Simulation(raw)


def test_a_body_above_the_water_falls_freely():
    raw = tank(density=500, min=[0.44, 0.6], max=[0.76, 0.7])
    raw["patches"]["tank"]["max"] = [1.2, 1.0]
    sim = gw.Simulation(raw)
    box = sim.bodies["box"]
    assert box.free["mass"] == pytest.approx(500 * 0.32 * 0.1)
    while sim.time < 0.2 - 1e-12:
        sim.step()
    # symplectic Euler with a constant g: v is exact, from the first step on (each step's own load,
    # here none, moves the body in that step)
    assert box.velocity[1] == pytest.approx(-9.81 * sim.time, rel=1e-9)
    assert box.force == pytest.approx([0.0, 0.0])


def test_a_3d_body_spinning_in_air_keeps_its_angular_momentum():
    """Euler's law (2.53) without a moment: the angular momentum R I R^T omega of a box spinning
    about no principal axis stays where it was (stepped exactly, free_body.hpp), its energy within
    2 % over a dozen large steps, and it falls at g."""
    raw = {"name": "spin", "dimensions": 3, "end_time": 0.25,
           "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.1, 0.05]]},
           "resolution": {"spacing": 0.05},
           "patches": {
               "tank": {"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [1.0, 1.0, 1.5]},
               "water": {"type": "free_surface", "geometry": "quad",
                         "points": [[-0.01, -0.01, 0.1], [1.01, -0.01, 0.1], [1.01, 1.01, 0.1], [-0.01, 1.01, 0.1]]},
               "box": {"type": "solid", "geometry": "box", "min": [0.3, 0.4, 0.9], "max": [0.7, 0.6, 1.0],
                       "density": 500, "initial_angular_velocity": [2.0, 0.3, 1.0]}}}
    sim = gw.Simulation(raw)
    box = sim.bodies["box"]
    inertia = np.asarray(box.free["inertia"])

    def momentum_and_energy():
        s = box.state
        r = np.asarray(s["rotation"])
        w = np.asarray(s["angular_velocity"])
        i_world = r @ inertia @ r.T
        return i_world @ w, 0.5 * w @ i_world @ w

    l0, e0 = momentum_and_energy()
    while sim.time < 0.25 - 1e-12:
        sim.step()
    l1, e1 = momentum_and_energy()
    assert sim.steps >= 5
    assert np.linalg.norm(l1 - l0) < 1e-9 * np.linalg.norm(l0)
    assert abs(e1 / e0 - 1) < 0.02
    assert np.allclose(box.force, 0.0)
    assert box.velocity[2] == pytest.approx(-9.81 * sim.time, rel=1e-9)
    # it turned: the quaternion is no longer the identity
    assert abs(box.orientation[0]) < 0.99


def test_a_heavy_box_comes_to_rest_on_the_floor():
    raw = tank(density=3000, min=[0.84, 0.10], max=[1.0, 0.2])
    raw["patches"]["water"]["points"] = [[-0.01, 0.15], [0.6, 0.15], [0.6, -0.01]]  # water on the left only
    raw["end_time"] = 0.5
    sim = gw.Simulation(raw)
    box = sim.bodies["box"]
    lowest = []
    sim.run(progress=False, callback=lambda s, row: lowest.append(box.position[1] - 0.05))
    # it falls 0.1 m onto the floor and stays there (the water reaches it as it runs out)
    assert min(lowest) > 0.5 * 0.04 - 1e-9  # never through the floor: the contact keeps Delta/2 clear
    assert lowest[-1] < 0.6 * 0.04


def test_the_wedge_entry_at_a_coarse_resolution(tmp_path):
    # Delta = 20 mm (6875 points, 28 steps, 2 s). Measured: the speed at 20 ms 3.93 m/s (experiment
    # 2.56, BEM 2.77), RMS off the experiment over the first 20 ms 0.98 m/s (cases/wedge_entry_2d/
    # README.md has the finer spacings, and test_the_wedge_entry_converges_to_the_experiment runs
    # them). c_S "auto" is 30 times the entry speed.
    rec = cases.wedge_entry(tmp_path, spacings=(0.02,), loads_compared=False)[0]
    assert rec["sound_speed"] == pytest.approx(30 * 5.05, rel=0.01)
    assert 2.9 < rec["velocity_20ms_m_s"] < 4.4  # decelerating, from 5.05 m/s
    assert rec["rms_velocity_experiment_m_s"] < 1.2
    assert (tmp_path / "wedge_entry_velocity.png").stat().st_size > 0


def test_a_body_in_the_fluid_turns_the_density_source_on():
    # "auto": the density source 0.01 with a body the fluid is outside of, the density correction
    # kept (docs/decisions/028-density-source-with-bodies.md); without bodies the source is 0
    with_body = gw.Simulation(tank(density=500), name="box").settings
    assert with_body.density_source == pytest.approx(0.01) and with_body.density_correction == 1.0
    raw = tank(density=500)
    del raw["patches"]["box"]
    without = gw.Simulation(raw, name="still").settings
    assert without.density_source == 0.0 and without.density_correction == 1.0
    given = tank(density=500)
    given["divergence_damping"] = {"density_source": 0.0}
    assert gw.Simulation(given, name="box").settings.density_source == 0.0  # a value given is kept


def test_a_wavemaker_keeps_the_density_correction_and_gets_the_source():
    # without the correction the surface layer of a wave tank loosens: the probes read the mean level
    # 11 cm high while the water's mass puts it 4 cm low (docs/decisions/031-density-correction-with-waves.md)
    raw = tank()
    del raw["patches"]["box"]
    raw["fluid"]["flood_points"] = [[0.6, 0.1]]
    raw["patches"]["piston"] = {"type": "solid", "geometry": "polyline", "points": [[0.2, 0.0], [0.2, 0.6]],
                                "wavemaker": {"type": "piston", "height": 0.02, "period": 1.2, "depth": 0.3}}
    st = gw.Simulation(raw, name="piston").settings
    assert st.density_correction == 1.0 and st.density_source == pytest.approx(0.01)


@pytest.mark.validation
def test_the_wedge_entry_converges_to_the_experiment(tmp_path):
    # 10 and 5 mm (about 2 min on 2 cores). Measured: RMS off the experiment 0.55 and 0.13 m/s, the
    # speed at 20 ms 3.05 and 2.59 m/s (experiment 2.56); without the density source 0.84 and 0.69
    recs = cases.wedge_entry(tmp_path, spacings=(0.01, 0.005), loads_compared=False)
    coarse, fine = (r["rms_velocity_experiment_m_s"] for r in recs)
    assert fine < 0.2 and fine < 0.5 * coarse
    assert abs(recs[1]["velocity_20ms_m_s"] - 2.56) < 0.25


def test_a_restart_continues_a_free_body_bit_for_bit(tmp_path):
    raw = tank(density=500)
    raw["end_time"] = 0.3
    raw["output"] = {"interval": 0.05, "checkpoint_interval": 0.1}
    whole = tmp_path / "whole"
    sim = gw.Simulation(copy.deepcopy(raw), name="box")
    sim.run(output=whole, progress=False)
    names = sorted(f for f in os.listdir(whole) if f.startswith("checkpoint_"))
    again = tmp_path / "again"
    shutil.copytree(whole, again)
    restarted = gw.Simulation.restart(again / names[0])
    assert 0 < restarted.time < 0.3
    restarted.run(progress=False)
    a, b = sim.bodies["box"].state, restarted.bodies["box"].state
    for k in ("centre", "rotation", "velocity", "surface_force"):
        np.testing.assert_array_equal(np.asarray(a[k]), np.asarray(b[k]), err_msg=k)
    np.testing.assert_array_equal(restarted.state()["position"], sim.state()["position"])
    assert open(again / "body_box.csv").read() == open(whole / "body_box.csv").read()


def test_settling_puts_the_clock_back_and_reports_the_wall_offset():
    raw = tank(density=500)
    del raw["patches"]["box"]
    aligned = gw.Simulation(copy.deepcopy(raw))
    assert aligned.wall_offset == pytest.approx(0.0, abs=1e-6) and aligned.settle_steps == 0
    raw["patches"]["anchor"] = {"type": "solid", "geometry": "box", "min": [-0.48, -0.03], "max": [-0.4, -0.02]}
    raw["fluid"]["settle"] = 5
    raw["fluid"]["initial_velocity"] = [0.1, 0.0]
    sim = gw.Simulation(raw)
    assert sim.wall_offset == pytest.approx(0.25, abs=1e-6)  # the floor's first layer 0.75 spacing up
    assert sim.time == 0.0 and sim.steps == 0
    np.testing.assert_allclose(sim.velocities, np.tile([0.1, 0.0], (len(sim.velocities), 1)))
    assert sim.positions[:, 1].min() < 0.75 * 0.04 - 1e-6  # the layer sank towards the floor


def test_a_box_released_at_zero_draft_sinks_past_its_floating_draft_in_half_a_period():
    # cases/floating_box_2d at 20 mm, its first 0.6 s: released with its bottom on the water, the box
    # (density 500, 0.32 x 0.16 m) sinks past the exact draft of 80 mm and turns back about half a
    # natural period (~0.83 s) later. Measured: deepest draft 118 mm (1.48 x exact) at 0.40 s. What
    # follows is not yet right (the case README: a near-wall flow erupts and the box floats high).
    case = cases.load("floating_box_2d")
    case["resolution"]["spacing"] = 0.02
    case["end_time"] = 0.6
    sim = gw.Simulation(case, base_dir=str(cases._repo() / "cases"))
    box = sim.bodies["box"]
    drafts, times = [], []
    sim.run(progress=False, callback=lambda s, row: (drafts.append(0.3 - (box.position[1] - 0.08)), times.append(s.time)))
    k = int(np.argmax(drafts))
    assert 1.2 * 0.08 < drafts[k] < 1.9 * 0.08
    assert 0.3 < times[k] < 0.55
    assert drafts[-1] < drafts[k]  # on its way back up
