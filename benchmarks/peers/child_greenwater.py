"""One greenwater run through its public Python API (``gw.Simulation``), in its own process, for
the peer comparison. Runs in the Python that greenwater is installed in (``pip install .``).

The case is a case dict (python/greenwater/case.py): the dam break is built here with the same
geometry as every peer (tank [0, W] x [0, H], column [0, a] x [0, 2a], flooded from its centre);
the Lobovsky case is cases/lobovsky_2d/case.json with the spacing replaced and no output written.
``greenwater_settings`` in the specification is a nested dict of case fields merged over that
case, e.g. {"integration": {"velocity": 1}}, so that each of greenwater's knobs runs as a series
of its own. Sensor pressure: greenwater's own probe (``Simulation.sample_pressure``: Shepard
interpolation over the points within h, thesis eq. 3.4).
"""

from __future__ import annotations

import copy
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_common as pc  # noqa: E402


def merge(base: dict, over: dict) -> dict:
    """``over`` merged into a copy of ``base``, nested dicts key by key."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def build_case(spec: dict) -> dict:
    W, H = spec["tank"]
    cw, ch = spec["column"]
    if spec["case"] == "dam_break":
        case = {
            "name": "peers_dam_break",
            "dimensions": 2,
            "gravity": [0.0, -spec["gravity"]],
            "fluid": {"density": spec["density"], "viscosity": spec["viscosity"],
                      "flood_points": [[0.5 * cw, 0.5 * ch]]},
            "resolution": {"spacing": spec["spacing"]},
            "patches": {
                "tank": {"type": "solid", "geometry": "box", "min": [0.0, 0.0], "max": [W, H]},
                "column": {"type": "free_surface", "geometry": "polyline",
                           "points": [[cw, -0.01], [cw, ch], [-0.01, ch]]},
            },
        }
    else:
        with open(spec["greenwater_case_file"], encoding="utf-8") as f:
            case = json.load(f)
        case["resolution"]["spacing"] = spec["spacing"]
        case.pop("output", None)
        case["name"] = "peers_lobovsky"
    case["end_time"] = spec["end_time"]
    return merge(case, spec.get("greenwater_settings") or {})


def main():
    spec = pc.load_spec()
    rec = pc.Recorder(spec)
    case = build_case(spec)
    with open(os.path.join(rec.work, "case.json"), "w", encoding="utf-8") as f:
        json.dump(case, f, indent=1)

    import greenwater as gw
    from greenwater import _core

    error = None
    sim = None
    try:
        sim = gw.Simulation(case)
    except Exception as e:  # noqa: BLE001 - an invalid override is reported, not raised
        rec.setup_done(0, note="set-up failed")
        rec.start_loop(0.0, 0)
        rec.finish(0.0, 0, pc.error_text(e))
        return
    rec.setup_done(sim.initial_points, {"case": sim.case, "sound_speed": sim.sound_speed,
                                        "threads": _core.openmp_threads(),
                                        "greenwater_version": getattr(gw, "__version__", None),
                                        "greenwater_module": os.path.dirname(gw.__file__)})
    sensors = rec.sensors
    want_p = spec["case"] == "lobovsky"
    end = spec["end_time"]
    state = {"stop": False}

    def sample(s):
        # greenwater's own probe gives the pressure at the sensor point itself
        probe = np.asarray(s.sample_pressure(sensors), float) if want_p else None
        return rec.sample(s.time, s.positions, pressures=probe)

    def callback(s, row):
        if rec.due(s.time) or s.time >= end - 1e-12:
            if sample(s) and not state["stop"]:
                state["stop"] = True
                raise RuntimeError(f"unstable at t = {s.time:.4f} s (non-finite or outside the tank)")

    sample(sim)
    rec.start_loop(sim.time, sim.steps)
    summary = {}
    try:
        summary = sim.run(until=end, output=None, progress=False, callback=callback)
    except Exception as e:  # noqa: BLE001 - a collapsed time step or an unstable state
        error = pc.error_text(e)
        summary = getattr(sim, "last_summary", {}) or {}
    extra = {"greenwater_summary": {k: summary.get(k) for k in (
        "points_removed", "volume_drift", "volume_drift_max", "krylov_iterations_mean", "threads",
        "phase_times", "max_speed_over_sound_speed", "sound_speed", "point_steps_per_second")}}
    if summary.get("points_removed"):
        extra["points_removed"] = summary["points_removed"]
    rec.finish(sim.time, sim.steps, error, extra)


if __name__ == "__main__":
    main()
