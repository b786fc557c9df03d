"""Flow-solver speed: point-steps per second and wall seconds per simulated second, with the phase
breakdown of the step (thesis §4.1), for the 2D dam break at about 5k, 20k and 80k points and the 3D
Lobovsky case.

    greenwater bench solver [--sizes 5000 20000 80000] [--steps 30] [--repeats 3] [--no-3d]
                            [--preconditioners jacobi amg] [--sound-speeds 0 auto] [--no-moving-tank]

Each configuration is run from its initial fill for `--steps` steps after 5 warm-up steps (the first
steps of a dam break, the flow already moving), `--repeats` times from scratch; the figures are
medians. Fixed inputs (no randomness), so runs are reproducible; thread count as set (OMP_NUM_THREADS).
With several preconditioners (or divergence_damping.sound_speed values) each configuration runs
with each, interleaved repeat by repeat, and the speed-up over the first is printed (same machine,
same run). The 2D dam break also runs with its tank swaying (an oscillation of 20 mm amplitude and
1 s period, moving bodies: cpp/src/solver/bodies.cpp), interleaved with the fixed tank; its ratio of
point-steps per second to the fixed tank's is printed (the moving geometry's cost).
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import statistics
import time
from pathlib import Path

import numpy as np


def _measure(case: dict, steps: int, warmup: int = 5) -> dict:
    import greenwater as gw

    sim = gw.Simulation(copy.deepcopy(case), name="bench")
    for _ in range(warmup):
        sim.step()
    t_sim0, phases0 = sim.time, sim.phase_times()
    n, its = [], []
    t0 = time.perf_counter()
    for _ in range(steps):
        row = sim.step()
        n.append(row["fluid_points"])
        its.append(row["iterations"])
    wall = time.perf_counter() - t0
    phases = {k: v - phases0.get(k, 0.0) for k, v in sim.phase_times().items()}
    return {"points": int(np.mean(n)), "wall": wall, "iterations": float(np.mean(its)), "point_steps_per_second": float(np.sum(n) / wall),
            "wall_s_per_simulated_s": wall / (sim.time - t_sim0), "phases": phases}


def main(argv=None) -> int:
    from greenwater.validation.cases import load
    import greenwater as gw

    p = argparse.ArgumentParser(prog="greenwater bench solver", description=__doc__.split("\n")[0])
    p.add_argument("--sizes", type=float, nargs="+", default=[5000, 20000, 80000], help="2D dam-break point counts")
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--no-3d", action="store_true", help="skip the 3D Lobovsky case")
    p.add_argument("--preconditioners", nargs="+", default=None, choices=("auto", "jacobi", "amg", "none"),
                   help="pressure_solver.preconditioner values to compare (default: the case's)")
    p.add_argument("--sound-speeds", nargs="+", default=None,
                   help="divergence_damping.sound_speed values to compare: m/s, 0 (incompressible) or auto")
    p.add_argument("--no-moving-tank", action="store_true", help="skip the swaying-tank row of the 2D dam break")
    p.add_argument("--output", default="results/bench_solver.json")
    a = p.parse_args(argv)
    rows = []
    configs = []
    base = load("dam_break_2d")
    for n in a.sizes:
        c = copy.deepcopy(base)
        c["resolution"]["spacing"] = 0.146 / round(math.sqrt(n / 2))  # a column of a x 2a holds 2 (a/Delta)^2 points
        configs.append((f"dam break 2D", c))
    if not a.no_3d:
        c = load("lobovsky_3d")
        configs.append(("Lobovsky 3D", c))
    print(f"threads: {gw.num_threads()}; {a.steps} steps after 5 warm-up, median of {a.repeats}")
    sound = [None] if not a.sound_speeds else [x if x == "auto" else float(x) for x in a.sound_speeds]
    pcs = [(pc, c_s, False) for pc in (a.preconditioners or [None]) for c_s in sound]
    print(f"{'case':16s} {'precond.':>8s} {'c_S':>5s} {'points':>8s} {'Mpt-steps/s':>12s} {'wall s/sim s':>13s} {'its':>5s}  "
          "phases (share of the step)")
    for label, c in configs:
        variants = []
        motions = pcs + ([(pcs[0][0], pcs[0][1], True)] if label.startswith("dam break") and not a.no_moving_tank else [])
        for pc, c_s, moving in motions:
            v = copy.deepcopy(c)
            if moving:  # the same dam break in a swaying tank
                v["patches"]["tank"]["oscillation"] = {"period": 1.0, "direction": [0.02, 0.0]}
            if pc is not None:
                v.setdefault("pressure_solver", {})["preconditioner"] = pc
            if c_s is not None:
                v.setdefault("divergence_damping", {})["sound_speed"] = c_s
            variants.append(v)
        runs = [[] for _ in variants]
        for _ in range(a.repeats):  # interleaved: machine noise falls on every variant alike
            for k, v in enumerate(variants):
                runs[k].append(_measure(v, a.steps))
        first = None
        for (pc, c_s, moving), rs in zip(motions, runs):
            med = lambda key: statistics.median(r[key] for r in rs)  # noqa: E731
            phases = {k: statistics.median(r["phases"][k] for r in rs) for k in rs[0]["phases"]}
            total = sum(phases.values()) or 1.0
            row = {"case": label + (", swaying tank" if moving else ""), "moving_tank": moving, "preconditioner": pc or c.get("pressure_solver", {}).get("preconditioner", "auto"),
                   "sound_speed": c_s if c_s is not None else c.get("divergence_damping", {}).get("sound_speed", "auto"),
                   "spacing": c["resolution"]["spacing"], "points": rs[0]["points"],
                   "point_steps_per_second": med("point_steps_per_second"),
                   "wall_s_per_simulated_s": med("wall_s_per_simulated_s"), "iterations": med("iterations"),
                   "phase_share": {k: v / total for k, v in phases.items()}}
            first = first or row
            row["speedup"] = row["point_steps_per_second"] / first["point_steps_per_second"]
            rows.append(row)
            share = ", ".join(f"{k} {100 * v:.0f}%" for k, v in
                              sorted(row["phase_share"].items(), key=lambda kv: -kv[1]) if v >= 0.01)
            ratio = f" (x{row['speedup']:.2f})" if len(motions) > 1 and row is not first else ""
            print(f"{row['case']:16s} {row['preconditioner']:>8s} {str(row['sound_speed']):>5s} {row['points']:8d} "
                  f"{row['point_steps_per_second'] / 1e6:12.3f} {row['wall_s_per_simulated_s']:13.1f} "
                  f"{row['iterations']:5.0f}  {share}{ratio}", flush=True)
    out = Path(a.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"threads": gw.num_threads(), "steps": a.steps, "repeats": a.repeats, "rows": rows},
                              indent=2))
    return 0
