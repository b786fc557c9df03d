"""A rigid tank solved two ways: its walls moved (the case's oscillation) or fixed in the tank's own
frame with the inertial body force g - a_tank(t) (``Simulation.set_body_force`` from the per-step
callback). Prints the sensor's impulse per period of the Kishiev cases for both (issue 19, item 3).

    python research/tank_frame.py [--spacing 0.01]

Both start with the water at rest relative to the tank (in the moving form the water starts at
the tank's speed A omega, which the tank frame's rest is).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

import greenwater as gw
from greenwater.statistics import impulse_per_period

CASES = Path(__file__).resolve().parents[1] / "cases" / "kishiev_sloshing_2d"


def run(file: str, frame: str, spacing: float, until: float):
    c = json.loads((CASES / file).read_text())
    c["resolution"]["spacing"] = spacing
    osc = c["patches"]["tank"]["oscillation"]
    amplitude, w = osc["direction"][0], 2 * math.pi / osc["period"]
    g = c.get("gravity", [0.0, -9.81])
    if frame == "tank":
        c["patches"]["tank"].pop("oscillation")
    else:
        c["fluid"]["initial_velocity"] = [amplitude * w, 0.0]
    sim = gw.Simulation(c)

    def body_force(t):  # g - a_tank, a_tank = -A w^2 sin(w t)
        return [g[0] + amplitude * w * w * math.sin(w * t), g[1]]

    if frame == "tank":
        sim.set_body_force(body_force(0.0))

    def callback(s, row):
        if frame == "tank":
            s.set_body_force(body_force(s.time))
        if row["max_speed"] > 24:
            raise RuntimeError(f"unstable at t = {s.time:.2f} s")

    t0 = time.perf_counter()
    note = ""
    try:
        sim.run(until=until, progress=False, callback=callback)
    except RuntimeError as e:
        note = str(e)
    p = sim.probes
    return impulse_per_period(p["time"], p["tank.p0"], osc["period"], 0.0)["impulses"], note, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spacing", type=float, default=0.01)
    a = ap.parse_args()
    for file, until in (("case_h120.json", 6.0), ("case.json", 2.0)):
        for frame in ("moving", "tank"):
            imp, note, wall = run(file, frame, a.spacing, until)
            print(f"{file:15s} {frame:6s} impulse per period {np.round(imp, 0).tolist()} Pa s {note} ({wall:.0f} s)",
                  flush=True)


if __name__ == "__main__":
    main()
