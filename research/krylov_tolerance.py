#!/usr/bin/env python3
"""How tight must the pressure solve be? The 2D dam break (a = 0.146 m, to t = 0.26 s) at the
given resolutions a / Delta, for each relative residual ``pressure_solver.max_error``: the front
and the residual height RMS off the converged interFoam reference (greenwater.validation),
steps, mean Krylov iterations per step and wall time.

    OMP_NUM_THREADS=1 python research/krylov_tolerance.py --ratios 20 40 80 --tolerances 1e-6 1e-5 1e-4 1e-3

Public API only (greenwater.Simulation, greenwater.validation.cases.load / converged_error).
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import time
from pathlib import Path

import numpy as np

import greenwater as gw
from greenwater.validation import cases

A, G = 0.146, 9.81


def run(ratio: int, tol: float) -> dict:
    case = cases.load("dam_break_2d")
    case["resolution"]["spacing"] = A / ratio
    case.setdefault("pressure_solver", {})["max_error"] = tol
    sim = gw.Simulation(copy.deepcopy(case), name="krylov_tolerance")
    T, Z, H = [], [], []

    def sample(s, row):  # the front and height as greenwater validate dam_break measures them
        x, d = s.positions, s.spacing
        T.append(s.time * math.sqrt(2 * G / A))
        Z.append((x[x[:, 1] < 3 * d, 0].max() + 0.5 * d) / A)
        wall = x[:, 0] < 0.05 * A
        H.append((x[wall, 1].max() + 0.5 * d) / A if wall.any() else math.nan)

    t0 = time.perf_counter()
    sim.run(until=0.26, progress=False, callback=sample)
    wall = time.perf_counter() - t0
    T, Z, H = map(np.asarray, (T, Z, H))
    return {"ratio": ratio, "max_error": tol, "points": sim.initial_points, "steps": sim.steps, "wall_time": wall,
            "krylov_iterations_mean": float(np.mean(sim.log["iterations"])),
            "rms_Z_converged": cases.converged_error(T, Z, "interFoam", "front"),
            "rms_H_converged": cases.converged_error(T, H, "interFoam", "height")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ratios", type=int, nargs="+", default=[20, 40, 80])
    ap.add_argument("--tolerances", type=float, nargs="+", default=[1e-6, 1e-5, 1e-4, 1e-3])
    ap.add_argument("--output", type=Path, default=None, help="JSON lines of the records [stdout only]")
    a = ap.parse_args()
    rows = []
    for r in a.ratios:
        for tol in a.tolerances:
            row = run(r, tol)
            rows.append(row)
            print(json.dumps(row), flush=True)
            if a.output:
                with open(a.output, "a", encoding="utf-8") as f:
                    f.write(json.dumps(row) + "\n")
    print(f"{'a/Δ':>4} {'max_error':>9} {'points':>7} {'steps':>6} {'iters':>6} {'wall s':>7} {'front':>7} {'height':>7}")
    for x in rows:
        print(f"{x['ratio']:4d} {x['max_error']:9.0e} {x['points']:7d} {x['steps']:6d} {x['krylov_iterations_mean']:6.1f} "
              f"{x['wall_time']:7.1f} {x['rms_Z_converged']:7.4f} {x['rms_H_converged']:7.4f}")


if __name__ == "__main__":
    main()
