"""Open boundaries (thesis §3.9.3, patch type "open"): the case fields, and Ritter's dam break on a
dry bed that leaves the channel through one (cases/ritter_open_2d, `greenwater validate ritter`)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from greenwater.case import CaseError, validate_case
from greenwater.validation import cases

CASE = Path(__file__).resolve().parents[2] / "cases" / "ritter_open_2d" / "case.json"


def test_an_open_patch_refuses_wall_and_motion_fields():
    raw = json.loads(CASE.read_text())
    raw["patches"]["outlet"]["wall"] = "free_slip"
    raw["patches"]["outlet"]["velocity"] = [[0.0, [0.1, 0.0]]]
    with pytest.raises(CaseError) as info:
        validate_case(raw)
    text = "\n".join(info.value.errors)
    assert "patches.outlet.wall: only solid patches have walls" in text
    assert "patches.outlet.velocity: only solid patches have motion" in text
    raw = json.loads(CASE.read_text())
    raw["patches"]["outlet"]["type"] = "exit"
    with pytest.raises(CaseError, match=r"patches\.outlet\.type"):
        validate_case(raw)


def test_ritter_dam_break_leaves_through_the_open_end(tmp_path):
    # greenwater validate ritter --quick: h0 / Delta = 10. Measured: depth 6.2 % of h0 RMS off
    # Ritter over the rarefaction at 0.2 / 0.4 / 0.6 s, the front 23 % slower than 2 sqrt(g h0)
    # (its thin tip is a few points: 10 % at 10 mm), and against a channel twice as long the
    # depth at 2.5 and 2.86 m differs by at most 2.5 % of h0 while 10 % of the water has left
    depth, open_end = cases.ritter(tmp_path, spacings=(0.02,), reflection_spacing=0.02, reflection_until=1.5)
    assert depth["depth_rms_h0"] < 0.1
    assert -0.35 < depth["front_speed_error"] < 0.02
    assert depth["volume_drift_max"] < 0.01
    assert open_end["points_left"] > 20  # the water went out ...
    assert open_end["depth_difference_max_h0"] < 0.05  # ... and nothing came back
    for chart in ("ritter_depth.png", "ritter_convergence.png", "ritter_open_boundary.png"):
        assert (tmp_path / chart).stat().st_size > 0


def test_appendix_j_tank_box_is_the_same_open_boundary_as_the_patch():
    # Ritter's channel with its open end given as appendix J's top-level tank (a box whose right
    # face is the outlet; the other faces lie away from the water): the same points as the open
    # patch, point for point, while the water leaves
    import copy

    import numpy as np

    import greenwater as gw

    base = cases.load("ritter_open_2d")
    base["resolution"]["spacing"] = 0.02
    tank = copy.deepcopy(base)
    del tank["patches"]["outlet"]
    tank["tank"] = {"min": [-0.05, -0.05], "max": [3.0, 1.0]}
    runs = [gw.Simulation(base), gw.Simulation(tank)]
    assert runs[1].case["patches"]["tank"]["type"] == "open"
    for sim in runs:
        sim.run(until=1.4, progress=False)
    assert len(runs[0].positions) < 480  # 500 at the start
    assert np.array_equal(runs[0].positions, runs[1].positions)
