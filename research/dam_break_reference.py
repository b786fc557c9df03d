#!/usr/bin/env python3
"""greenwater's converged reference for the 2D dam break, in the peers' geometry.

A water column a wide and 2a high in the left corner of a tank 4a x 4a (a = 1 m, no-slip walls,
water at 1000 kg/m^3 and 1e-6 m^2/s), released at t = 0 and run to T = t sqrt(2 g / a) = 3.2,
with greenwater's default settings at the resolutions a / Delta given. Every step records

* x_front_over_a: the foremost point within 3 Delta of the floor, plus Delta / 2, over a;
* height_over_a: the highest point within 0.05 a of the left wall, plus Delta / 2, over a;

and writes cases/dam_break_2d/reference/greenwater_a1m_<N>.csv (T,t,x_front_over_a,height_over_a)
and, beside it, a .json with its points, steps and wall time. The same quantities as
benchmarks/peers/openfoam/dam_break.py reports for interFoam (its bottom row of cells, and its
column of cells next to the left wall), so the two references can be compared directly.

    OMP_NUM_THREADS=2 python research/dam_break_reference.py 50 100 200

Public API only (greenwater.Simulation).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

import numpy as np

import greenwater as gw

G = 9.81
ROOT = Path(__file__).resolve().parents[1]


def case(a: float, per_a: int, T_end: float) -> dict:
    return {
        "description": "2D dam break in the peers' geometry: column a x 2a, tank 4a x 4a",
        "dimensions": 2,
        "end_time": T_end / math.sqrt(2 * G / a),
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.5 * a, a]]},
        "resolution": {"spacing": a / per_a},
        "patches": {
            "tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [4 * a, 4 * a]},
            "column": {"type": "free_surface", "geometry": "polyline",
                       "points": [[a, -0.1 * a], [a, 2 * a], [-0.1 * a, 2 * a]]},
        },
    }


def run(per_a: int, a: float = 1.0, T_end: float = 3.2, out: Path | None = None) -> Path:
    sim = gw.Simulation(case(a, per_a, T_end), name=f"dam_break_reference_{per_a}")
    d = sim.spacing
    rows = []

    def sample(s, row):
        x = s.positions
        floor = x[:, 1] < 3 * d
        wall = x[:, 0] < 0.05 * a
        front = (x[floor, 0].max() + 0.5 * d) / a if floor.any() else math.nan
        height = (x[wall, 1].max() + 0.5 * d) / a if wall.any() else math.nan
        rows.append((s.time * math.sqrt(2 * G / a), s.time, front, height))

    t0 = time.perf_counter()
    sim.run(until=sim.case["end_time"], progress=False, callback=sample)
    wall = time.perf_counter() - t0
    out = out or ROOT / "cases" / "dam_break_2d" / "reference"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"greenwater_a1m_{per_a}.csv"
    with open(path, "w", encoding="utf-8") as f:
        f.write("T,t,x_front_over_a,height_over_a\n")
        for r in rows:
            f.write(f"{r[0]:.5f},{r[1]:.6f},{r[2]:.5f},{r[3]:.5f}\n")
    meta = {"solver": "greenwater", "version": gw.__version__, "settings": "defaults", "cells_per_a": per_a,
            "points": int(sim.initial_points), "steps": int(sim.steps), "wall_s": round(wall, 1),
            "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
            "command": f"python research/dam_break_reference.py {per_a}"}
    path.with_suffix(".json").write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    print(f"a/Delta = {per_a}: {sim.initial_points} points, {sim.steps} steps, {wall:.0f} s -> {path}", flush=True)
    return path


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("per_a", type=int, nargs="+", help="resolutions a / Delta")
    p.add_argument("--output", type=Path, default=None, help="folder (default cases/dam_break_2d/reference)")
    a = p.parse_args(argv)
    for n in a.per_a:
        run(n, out=a.output)


if __name__ == "__main__":
    main()
