"""Inlets (thesis §3.9.2, patch type "inlet"): the case fields, the points an inlet makes, a current
through a channel from an inlet to an open boundary (cases/channel_current_2d, `greenwater validate
channel_current`) and the wave tank an inlet and a relaxation zone feed (cases/wave_tank_2d/case_inlet.json)."""
from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

import greenwater as gw
from greenwater import waves
from greenwater.case import CaseError, validate_case
from greenwater.validation import cases

ROOT = Path(__file__).resolve().parents[2]
CHANNEL = json.loads((ROOT / "cases" / "channel_current_2d" / "case.json").read_text())


def channel(**changes) -> dict:
    c = copy.deepcopy(CHANNEL)
    c.pop("description")
    c.pop("output")
    c["resolution"]["spacing"] = 0.05
    c.update(changes)
    return c


def test_an_inlet_needs_a_far_field_and_refuses_wall_fields():
    raw = channel()
    raw.pop("waves")
    raw.pop("relaxation_zones")
    raw["patches"]["inlet"]["wall"] = "free_slip"
    with pytest.raises(CaseError) as info:
        validate_case(raw)
    text = "\n".join(info.value.errors)
    assert "patches.inlet.type: an inlet imposes the far field of the waves section" in text
    assert "patches.inlet.wall: only solid patches have walls" in text
    raw = channel()
    raw["waves"]["return_current"] = True
    with pytest.raises(CaseError, match=r"waves\.return_current: only for waves"):
        validate_case(raw)
    raw = channel()
    raw["waves"]["ramp"] = -1
    with pytest.raises(CaseError, match=r"waves\.ramp"):
        validate_case(raw)


def test_an_inlet_patch_must_be_planar():
    raw = channel()
    raw["patches"]["inlet"]["points"] = [[0.0, 0.0], [0.0, 0.5], [-0.2, 1.0]]
    with pytest.raises(CaseError, match=r"patches\.inlet: .*planar"):
        gw.Simulation(**raw)


def test_add_inlet_names_the_inlet_patches():
    sim = gw.Simulation(**channel(end_time=0.1))
    with pytest.raises(ValueError, match=r"'floor' is not of type \"inlet\" \(inlet patches: \['inlet'\]\)"):
        sim.add_inlet("floor", waves.Current([0.1, 0.0]), still_water_level=0.5)


def test_still_water_at_an_inlet_stays_still():
    # a still far field: nothing enters, nothing leaves, the pressure stays hydrostatic
    raw = channel(end_time=1.0)
    raw["fluid"]["initial_velocity"] = [0.0, 0.0]
    raw["waves"]["velocity"] = [0.0, 0.0]
    raw.pop("relaxation_zones")
    sim = gw.Simulation(**raw)
    sim.run(progress=False)
    assert sim.points_created == 0 and sim.points_removed == 0
    assert np.abs(sim.velocities).max() < 1e-4  # measured 1.4e-5 m/s after 3 s
    # the PBD volumes next to the open ends, where the row outside is left out, count a little large
    assert abs(sim.log["volume"][-1] / sim.initial_volume - 1) < 5e-3


def test_an_inlet_makes_the_far_fields_volume_flux():
    # each lane below the surface makes U dt / Delta points a step: over t the inlet makes U h t / Delta^2
    # points (10 lanes at 50 mm under 0.5 m, 0.2 m/s), the last row of each lane possibly still behind
    sim = gw.Simulation(**channel(end_time=4.0))
    sim.run(progress=False)
    made = sim.points_created
    assert abs(made - 0.2 * 0.5 * 4.0 / 0.05 ** 2) <= 10, made
    assert made == int(np.sum(sim.log["created"]))


def test_current_through_a_channel_balances_its_fluxes(tmp_path):
    # greenwater validate channel_current --quick: 50 mm, 20 s. Measured: in 0.1000, out 0.1000 m^2/s
    # over 10-20 s (the first seconds fill in the rows the start lacks), mean level within 3 mm
    rec, = cases.channel_current(tmp_path, spacings=(0.05,))
    assert abs(rec["flux_in_error"]) < 0.01
    assert abs(rec["flux_imbalance"]) < 0.01
    assert rec["surface_deviation_max_m"] < 0.25 * 0.05  # a quarter of a spacing
    assert abs(rec["mean_velocity_error"]) < 0.1
    assert rec["volume_drift_max"] < 0.03
    assert (tmp_path / "channel_current.png").stat().st_size > 0


def test_an_inlet_and_a_relaxation_zone_make_the_target_wave(tmp_path):
    # the inlet wave tank at 40 mm (H / Delta = 5.5) to 12 s: in the generating zone the wave's first
    # harmonic is the far field's within 10 % (measured against H -1 to -7 % at 1-2.5 m; Fenton's first
    # harmonic is 0.979 H); the volume stays within 1 % (measured 0.47 % to 24 s)
    rec = cases.wave_tank(tmp_path, spacing=0.04, until=12.0, file="case_inlet.json")
    assert abs(rec["target_first_harmonic_height_m"] / rec["target_height_m"] - 0.979) < 0.002, rec
    near = [rec["heights_m"][x] for x in ("1", "1.5", "2", "2.5")]
    assert all(abs(h / rec["target_first_harmonic_height_m"] - 1) < 0.1 for h in near), near
    assert rec["volume_drift_max"] < 0.01
    # the inlet's ledger, both ways, with the far field's fluid behind the plane in the PBD density:
    # the points it made less those removed behind it follow the far field's inflow to within what
    # the lanes' candidates hold at that instant (up to half a point per submerged lane, 25 lanes
    # here). Measured at 12 s: 4 out against the far field's 9.8 (at 24 s 15 against 14.1); with
    # the one-sided ledger 30 against 9.8, and growing (docs/decisions/035-the-far-fields-fluid-beyond-an-inlet.md)
    assert abs(rec["inlet_net_points"] - rec["inlet_far_field_points"]) < 12, rec
    assert rec["stopped"] is None
    assert (tmp_path / "wave_tank_inlet.png").stat().st_size > 0


def test_waves_add_ramp_and_return_their_mass_transport():
    a = waves.Airy(height=0.2, period=1.6, depth=1.0)
    c = waves.Current([0.1, 0.0])
    s = a + c
    p = np.array([[0.3, -0.4], [1.0, -0.1]])
    np.testing.assert_allclose(s.velocity(p, 0.7), a.velocity(p, 0.7) + [0.1, 0.0], atol=1e-14)
    np.testing.assert_allclose(s.elevation(p, 0.7), a.elevation(p, 0.7), atol=1e-14)
    r = waves.Ramped(a, 3.2)
    assert r.factor(0.0) == 0.0 and r.factor(3.2) == 1.0 and abs(r.factor(1.6) - 0.5) < 1e-12
    np.testing.assert_allclose(r.velocity(p, 1.6), 0.5 * a.velocity(p, 1.6), atol=1e-14)
    assert r.period == a.period
    # the ramp's rate enters the acceleration: r a + r' u
    dr = 0.5 * np.pi / 3.2 * np.sin(np.pi * 1.0 / 3.2)
    np.testing.assert_allclose(r.acceleration(p, 1.0), r.factor(1.0) * a.acceleration(p, 1.0) + dr * a.velocity(p, 1.0),
                               atol=1e-12)
    f = waves.Fenton(height=0.2196, period=1.6, depth=1.0)
    assert abs(waves.mean_mass_flux(f, f.period, 1.0) / f.mass_flux - 1) < 1e-3
    back = waves.with_return_current(a)
    assert abs(waves.mean_mass_flux(back, 1.6, 1.0)) < 1e-9
    assert waves.mean_mass_flux(a, 1.6, 1.0) > 0
