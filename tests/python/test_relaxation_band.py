"""Relaxation zones along a patch (thesis §3.9.4: x_R the distance from the boundary normalised by
the zone's length, x_R = 1 on it): a band within ``width`` of a solid, open or inlet patch."""
from __future__ import annotations

import numpy as np

import greenwater as gw


def _dam_break(zone: dict | None, until: float = 0.5) -> gw.Simulation:
    # a 0.5 m column in a 2 m tank whose right wall is its own patch; the front reaches the zone
    # in front of that wall (x > 1.6 m) at about 0.3 s
    case = {
        "dimensions": 2,
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.25, 0.25]]},
        "resolution": {"spacing": 0.025},
        "patches": {
            "tank": {"type": "solid", "geometry": "polyline", "points": [[2, 1], [0, 1], [0, 0], [2, 0]]},
            "right": {"type": "solid", "geometry": "polyline", "points": [[2, 0], [2, 1]]},
            "column": {"type": "free_surface", "geometry": "polyline", "points": [[0.5, -0.01], [0.5, 0.5], [-0.01, 0.5]]},
        },
        "relaxation_zones": {"absorber": zone} if zone else {},
    }
    sim = gw.Simulation(case)
    sim.run(until=until, progress=False)
    return sim


def test_a_band_along_a_straight_wall_is_the_box_in_front_of_it():
    # in front of the straight wall x = 2 the band's x_R = 1 - (2 - x) / 0.4 is the box's
    # (x - 1.6) / 0.4: the outgoing target's normal (-1, 0) from the closest point and the
    # source's blend the same; they differ by round-off only
    common = {"target": "outgoing", "source": True, "weighting": "spiky", "beta": 3.0}
    box = _dam_break({"min": [1.6, 0], "max": [2, 1], "outer": "+x", **common})
    band = _dam_break({"patch": "right", "width": 0.4, "min": [1.6, 0], "max": [2, 1], **common})
    free = _dam_break(None)
    assert band.relaxation_zones["absorber"]["patch"] == "right"
    assert len(box.positions) == len(band.positions) == len(free.positions)
    assert np.max(np.abs(box.positions - band.positions)) < 1e-6
    assert np.max(np.abs(box.positions - free.positions)) > 1e-3  # the zone acted


def test_a_still_band_absorbs_next_to_the_patch_only():
    # the band within 0.3 m of the right wall, no clip box: until the front reaches it the run is
    # the free one point for point; once the water hits the wall the band takes its energy out
    # (measured at 0.9 s: kinetic energy per unit mass in x > 1.7 m 0.96 against 1.56 J/kg, the
    # run-up on the wall 0.30 against 0.43 m)
    band = _dam_break({"patch": "right", "width": 0.3, "target": "still", "rate": 40.0}, until=0.2)
    free = _dam_break(None, until=0.2)
    assert band.positions[:, 0].max() < 1.7
    assert np.array_equal(band.positions, free.positions)
    energy, run_up = [], []
    for sim in (band, free):
        sim.run(until=0.9, progress=False)
        near = sim.positions[:, 0] > 1.7
        assert near.sum() > 50
        energy.append(0.5 * np.mean(np.sum(sim.velocities[near] ** 2, axis=1)))
        run_up.append(sim.positions[near, 1].max())
    assert energy[0] < 0.75 * energy[1]
    assert run_up[0] < run_up[1] - 0.05


def test_the_python_api_names_a_bands_bad_fields():
    import pytest

    sim = _dam_break(None, until=0.01)
    with pytest.raises(ValueError, match="patch 'nope' is not a solid, open or inlet patch"):
        sim.add_relaxation_zone("z", patch="nope", width=0.3)
    with pytest.raises(ValueError, match="width must be a distance > 0"):
        sim.add_relaxation_zone("z", patch="right", width=0.0)
    with pytest.raises(ValueError, match="outer is the patch itself"):
        sim.add_relaxation_zone("z", patch="right", width=0.3, outer="+x")
    with pytest.raises(ValueError, match="a box zone needs min and max"):
        sim.add_relaxation_zone("z", outer="+x")
    sim.add_relaxation_zone("z", patch="right", width=0.3, target="outgoing")
    assert sim.relaxation_zones["z"] == {"min": None, "max": None, "outer": None, "target": "outgoing",
                                         "weighting": "exponential", "beta": 3.5, "rate": None,
                                         "elevation": False, "patch": "right", "width": 0.3}
