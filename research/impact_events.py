"""What coincides with the pressure drops at sensor 1 of the Lobovsky 2D impact .

Steps the case one step at a time through the impact and counts, in a box of 30 x 30 mm at the
sensor (the corner of the floor and the downstream wall): points entering the band within one
spacing of a wall (there a point gets its boundary point and loses its damping source, §3.4.2,
fluid_solver.cpp), points stopped at the wall clearance (their velocity into the wall removed), and
kind flips (fluid <-> free surface, §3.5). Prints, for each event, the share of the sum of the
squared pressure changes that falls in steps with it, and lists the largest drops.

    python research/impact_events.py [--spacing 0.005] [--seed 0] [--settings JSON]

Measured (5 mm, seed 0, t = 0.415-0.50 s, 160 steps): entering the band 54 steps, 49 %
of the sum; kind flips 22 steps, 40 %; stops at the clearance 21 steps, 12 % (mean |dp| 353 Pa
against 372 without). Three of the four largest drops come with none of these events.
"""
from __future__ import annotations

import argparse
import json

import numpy as np

import greenwater as gw
from greenwater.validation import cases

FREE_SURFACE = 5  # greenwater.simulation.KINDS
TANK_LENGTH = 1.61


def step_events(spacing: float, seed: int, settings: dict, start: float, end: float, box: float = 0.03) -> list:
    case = cases.load("lobovsky_2d")
    case["resolution"]["spacing"] = spacing
    sim = gw.Simulation(case, name="impact_events", core_settings=settings)
    if seed:
        sim.set_velocities(np.random.default_rng(seed).normal(0.0, 1e-4, np.asarray(sim.positions).shape))
    while sim.time < start:
        sim.step()
    clearance = 0.48 * spacing * 1.01  # solver_settings.hpp wall_clearance, and enforce_walls' touching band
    rows, prev = [], None
    while sim.time < end:
        sim.step()
        s = sim.state()
        nf = s["fluid_size"]
        x, u, kind = s["position"][:nf], s["velocity"][:nf], s["kind"][:nf]
        to_wall, to_floor = TANK_LENGTH - x[:, 0], x[:, 1]
        near = (to_wall < box) & (to_floor < box)
        wall_nearer = to_wall < to_floor
        dist = np.where(wall_nearer, to_wall, to_floor)
        into = np.where(wall_nearer, u[:, 0], -u[:, 1])  # velocity into the nearer wall
        band = near & (dist < spacing)
        ev = {"t": sim.time, "p": sim.probes["p0"][-1], "enter": 0, "stop": 0, "flip": 0}
        # points keep their index between steps except when the cloud is re-sorted (every 25 steps)
        if prev is not None and len(prev["x"]) == nf and np.median(np.linalg.norm(x - prev["x"], axis=1)) < spacing:
            ev["enter"] = int(np.sum(band & ~prev["band"]))
            ev["stop"] = int(np.sum(near & (dist < clearance) & (prev["into"] > 0.3) & (into < 0.05 * prev["into"])))
            ev["flip"] = int(np.sum(near & (kind != prev["kind"])))
        rows.append(ev)
        prev = {"x": x.copy(), "into": into, "band": band, "kind": kind.copy()}
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.005)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--settings", default="{}", help="solver settings applied over the case's (names of _core.SolverSettings; enums as their names)")
    ap.add_argument("--start", type=float, default=0.415)
    ap.add_argument("--end", type=float, default=0.50)
    a = ap.parse_args(argv)
    rows = step_events(a.spacing, a.seed, json.loads(a.settings), a.start, a.end)
    p = np.array([r["p"] for r in rows])
    dp = np.diff(p, prepend=p[0])
    total = float(np.sum(dp ** 2)) or 1.0
    big = dp < -400
    print(f"{len(rows)} steps over {a.start}-{a.end} s; {int(big.sum())} drops below -400 Pa")
    for name, label in (("enter", "a point enters the wall band"), ("flip", "a kind flip"),
                        ("stop", "a point stopped at the clearance")):
        has = np.array([r[name] > 0 for r in rows])
        with_ = np.mean(np.abs(dp[has])) if has.any() else 0.0
        without = np.mean(np.abs(dp[~has])) if (~has).any() else 0.0
        print(f"{label:34s} {int(has.sum()):4d} steps, {np.sum(dp[has] ** 2) / total:.2f} of sum dp^2, "
              f"{int(np.sum(has & big))} of the drops; mean |dp| {with_:.0f} / {without:.0f} Pa with / without")
    for i in np.argsort(dp)[:10]:
        r = rows[i]
        print(f"  t = {r['t']:.4f} s: dp = {dp[i]:6.0f} Pa, p = {r['p']:5.0f}, enter {r['enter']}, flip {r['flip']}, stop {r['stop']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
