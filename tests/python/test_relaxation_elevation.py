"""Relaxation of the free-surface elevation in a zone (thesis §3.9.4, (3.101) on eta), by mass:
points added on top of the zone's columns and taken from them (cpp/src/solver/relaxation.cpp)."""
from __future__ import annotations

import copy

import numpy as np
import pytest

import greenwater as gw
from greenwater.case import CaseError

SPACING = 0.04
DEPTH = 0.4
WIDTH = 2.0

CASE = {
    "dimensions": 2,
    "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.5, 0.2]]},
    "resolution": {"spacing": SPACING},
    "patches": {
        "tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [WIDTH, 1]},
        "water": {"type": "free_surface", "geometry": "polyline", "points": [[-0.01, DEPTH], [WIDTH + 0.01, DEPTH]]},
    },
    # the zone over the right 0.6 m of the tank, the target fully imposed at the wall x = 2
    "relaxation_zones": {"level": {"min": [1.4, 0], "max": [WIDTH, 1], "outer": "+x", "target": "still",
                                   "elevation": True, "still_water_level": DEPTH}},
    "wave_probes": [[0.3, 0.2], [1.0, 0.2], [1.9, 0.2]],
}


def _tank(level: float | None, elevation: bool = True, until: float = 0.0) -> gw.Simulation:
    case = copy.deepcopy(CASE)
    zone = case["relaxation_zones"]["level"]
    zone["elevation"] = elevation
    if level is not None:
        zone["still_water_level"] = level
    sim = gw.Simulation(case)
    if until > 0:
        sim.run(until=until, progress=False)
    return sim


@pytest.mark.parametrize("level", [DEPTH + 0.06, DEPTH - 0.06])
def test_the_zone_brings_the_tanks_water_to_the_target_level(level):
    # the still tank at 0.40 m relaxed towards 0.46 (0.34) m: the water the target asks for,
    # 2 m x 0.06 m = 75 points of 0.04^2 m^2, enters (leaves) through the zone's surface, and the
    # level along the whole tank follows (measured at 4 s: the probes at 0.448-0.464 / 0.346-0.348
    # m with +59 / -70 points: the layer added on top stands a little looser than the bulk)
    sim = _tank(None)
    n0 = len(sim.positions)
    sim = _tank(level, until=4.0)
    want = round(WIDTH * (level - DEPTH) / SPACING ** 2)
    ledger = sim.relaxation_ledger("level")
    made = len(sim.positions) - n0
    assert made == ledger["created"] - ledger["removed"]
    assert abs(made - want) <= 0.3 * abs(want)
    eta = [float(np.asarray(sim.probes[k])[-1]) for k in sim.wave_probe_names]
    assert max(abs(e - level) for e in eta) < 0.75 * SPACING
    assert sum(sim.log["created"]) == ledger["created"] and sum(sim.log["removed"]) == ledger["removed"]


def test_at_its_target_level_the_zone_leaves_the_water_alone():
    # the target is the level the tank already has: no column is half a point off, so no point is
    # made or taken, and the run is the run without the elevation relaxation point for point
    sim = _tank(DEPTH, until=1.0)
    plain = _tank(DEPTH, elevation=False, until=1.0)
    assert sim.relaxation_ledger("level") == {"created": 0, "removed": 0}
    assert np.array_equal(sim.positions, plain.positions)


def test_the_ledger_survives_a_restart(tmp_path):
    # a run continued from its first checkpoint makes and takes the same points and counts them
    # from where the checkpoint left off
    case = copy.deepcopy(CASE)
    case["relaxation_zones"]["level"]["still_water_level"] = DEPTH + 0.06
    case.update(end_time=1.0, output={"interval": 0.25, "checkpoint_interval": 0.4})
    sim = gw.Simulation(copy.deepcopy(case), name="case")
    sim.run(output=tmp_path / "whole", progress=False)
    first = sorted(p for p in (tmp_path / "whole").iterdir() if p.name.startswith("checkpoint_"))[0]
    again = gw.Simulation.restart(first)
    assert 0 < again.relaxation_ledger("level")["created"] < sim.relaxation_ledger("level")["created"]
    again.run(progress=False)
    assert again.relaxation_ledger("level") == sim.relaxation_ledger("level")
    assert np.array_equal(again.positions, sim.positions)


def test_bad_elevation_settings_name_the_field():
    case = copy.deepcopy(CASE)
    case["relaxation_zones"]["level"]["target"] = "outgoing"
    del case["relaxation_zones"]["level"]["still_water_level"]
    with pytest.raises(CaseError, match=r"relaxation_zones\.level\.elevation"):
        gw.Simulation(case)
    case = copy.deepcopy(CASE)
    del case["relaxation_zones"]["level"]["still_water_level"]
    with pytest.raises(CaseError, match=r"relaxation_zones\.level\.still_water_level"):
        gw.Simulation(case)
    case = copy.deepcopy(CASE)
    case["relaxation_zones"]["level"]["elevation"] = "yes"
    with pytest.raises(CaseError, match=r"relaxation_zones\.level\.elevation"):
        gw.Simulation(case)
    sim = _tank(DEPTH, elevation=False)
    with pytest.raises(ValueError, match="still_water_level"):
        sim.add_relaxation_zone("z", [0, 0], [1, 1], "+x", "still", elevation=True)
    with pytest.raises(ValueError, match="outgoing"):
        sim.add_relaxation_zone("z", [0, 0], [1, 1], "+x", "outgoing", elevation=True)
    with pytest.raises(ValueError, match="no relaxation zone named"):
        sim.relaxation_ledger("nothing")
