"""Still water with a fixed body or a wall off the initial lattice: the largest fluid speed over
time (docs/decisions/019-free-body-coupling.md "Open", 021-settling-the-initial-fill.md).

A 2D tank 2 m x 0.6 m holds still water 0.3 m deep at a spacing of 20 mm; each configuration adds
one thing:

    aligned        nothing (every wall Delta/2 off the lattice)
    floor          a small patch below the tank that shifts the lattice, so the floor stands 0.75 Delta off
    box_aligned    a fixed box 0.30 x 0.10 m submerged, every wall Delta/2 off the lattice
    box            the same box with its bottom 0.75 Delta off
    piercing       a fixed box piercing the surface, its sides 0.75 Delta off

    python research/near_wall_flow.py [--until 2] [--settle 0] [CONFIG ...]

Prints the largest speed every 0.25 s and the point that has it at the end.
"""
from __future__ import annotations

import argparse

import numpy as np

import greenwater as gw

BOXES = {
    "box_aligned": {"min": [0.84, 0.10], "max": [1.14, 0.20]},
    "box": {"min": [0.84, 0.105], "max": [1.14, 0.20]},
    "piercing": {"min": [0.845, 0.22], "max": [1.145, 0.375]},
}


def case(config: str, until: float, settle: int) -> dict:
    c = {
        "name": f"near_wall_{config}", "dimensions": 2, "end_time": until,
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.05]], "settle": settle},
        "resolution": {"spacing": 0.02},
        "patches": {
            "tank": {"type": "solid", "geometry": "box", "min": [0.0, 0.0], "max": [2.0, 0.6]},
            "water": {"type": "free_surface", "geometry": "polyline", "points": [[-0.01, 0.3], [2.01, 0.3]]},
        },
    }
    if config == "floor":
        c["patches"]["anchor"] = {"type": "solid", "geometry": "box", "min": [-0.5, -0.015], "max": [-0.4, -0.01]}
    elif config in BOXES:
        c["patches"]["body"] = {"type": "solid", "geometry": "box", **BOXES[config]}
    elif config != "aligned":
        raise SystemExit(f"unknown configuration {config!r}; choose among aligned, floor, {', '.join(BOXES)}")
    return c


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", default=["aligned", "floor", "box_aligned", "box", "piercing"])
    ap.add_argument("--until", type=float, default=2.0)
    ap.add_argument("--settle", type=int, default=0, help="fluid.settle steps")
    a = ap.parse_args()
    for config in a.configs:
        sim = gw.Simulation(case(config, a.until, a.settle))
        speeds, next_t = [], 0.25
        while sim.time < a.until - 1e-9:
            sim.step()
            if sim.time >= next_t - 1e-9:
                speeds.append(float(np.linalg.norm(sim.velocities, axis=1).max()))
                next_t += 0.25
        u = np.linalg.norm(sim.velocities, axis=1)
        x = sim.positions[int(np.argmax(u))]
        print(f"{config:12s} wall offset {sim.wall_offset:.2f} spacings; largest speed every 0.25 s, m/s: "
              + " ".join(f"{s:.3f}" for s in speeds) + f"; fastest point at ({x[0]:.3f}, {x[1]:.3f}) m", flush=True)


if __name__ == "__main__":
    main()
