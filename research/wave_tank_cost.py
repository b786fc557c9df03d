"""What the numerical wave tank (cases/wave_tank_2d, piston) costs per wave period at several
spacings (points per wave height H/Delta), and where the step's time goes (the phases of the step,
bodies = the wavemaker, relaxation in momentum). A short run from rest: the first ``until``
seconds (the wave train ramps up over two periods).

    python research/wave_tank_cost.py [--file case_inlet.json] [--spacings 0.04 0.02 0.01 0.0055] [--until 1.6]

``--file``: the case of cases/wave_tank_2d (case.json: the piston; case_inlet.json: the inlet and
its generating zone; case_flap.json; case_source.json). The wave's height for H/Delta is the
wavemaker's target, or the far field's for the inlet.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import greenwater as gw

CASE = Path(__file__).resolve().parents[1] / "cases" / "wave_tank_2d"


def _wave(case: dict) -> dict:
    """The generated wave's height and period: a wavemaker's target or the waves section's."""
    for patch in case["patches"].values():
        if "wavemaker" in patch:
            return patch["wavemaker"]
    for source in case.get("momentum_sources", {}).values():
        if "height" in source:
            return source
    waves = case["waves"]
    return next(iter(waves.values())) if "height" not in waves else waves


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spacings", type=float, nargs="+", default=[0.04, 0.02, 0.01])
    ap.add_argument("--until", type=float, default=1.6)
    ap.add_argument("--file", default="case.json")
    a = ap.parse_args()
    with open(CASE / a.file, encoding="utf-8") as f:
        base = json.load(f)
    wm = _wave(base)
    for dx in a.spacings:
        case = json.loads(json.dumps(base))
        case["resolution"]["spacing"] = dx
        case.pop("output", None)
        sim = gw.Simulation(case, base_dir=str(CASE), name="wave_tank_cost")
        t0 = time.perf_counter()
        # in chunks of a tenth of the window, each reported: a run too long to finish still
        # leaves its cost so far
        for k in range(1, 11):
            sim.run(until=a.until * k / 10, progress=False)
            print(f"  {1000 * dx:g} mm: t = {sim.time:.3f} s, {sim.steps} steps, {time.perf_counter() - t0:.0f} s",
                  flush=True)
        wall = time.perf_counter() - t0
        ps = float(np.sum(sim.log["fluid_points"])) / wall
        phases = sim.phase_times()
        total = sum(phases.values())
        share = ", ".join(f"{k} {100 * v / total:.0f} %" for k, v in sorted(phases.items(), key=lambda kv: -kv[1]) if v > 0.01 * total)
        print(f"H/Delta {wm['height'] / dx:.1f} ({1000 * dx:g} mm): {sim.initial_points} points, {sim.steps} steps, "
              f"{wall:.1f} s for {a.until:g} s: {wall / a.until * wm['period']:.1f} wall s per period, "
              f"{ps:.3g} point-steps/s; {share}", flush=True)


if __name__ == "__main__":
    main()
