"""The walls' Neumann rows, Taylor (3.59) against second order (the tangential curvature from a
quadratic fit at the parent), on the wall loads of two shipped cases: the Kishiev H = 120 mm sensor's
impulse per period and the Lobovsky H = 300 mm sensor-1 / sensor-2 impulse and peak
(docs/decisions/023-second-order-wall-rows.md).

    python research/wall_neumann.py [--spacing 0.01 0.005] [--cases kishiev lobovsky]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import greenwater as gw
from greenwater.statistics import impulse_per_period
from greenwater.validation.compare import pressure_peak_and_impulse

ROOT = Path(__file__).resolve().parents[1] / "cases"


def kishiev(form: str, spacing: float):
    c = json.loads((ROOT / "kishiev_sloshing_2d" / "case_h120.json").read_text())
    c["resolution"]["spacing"] = spacing
    c["end_time"] = 10.5
    c.setdefault("pressure_solver", {})["wall_neumann"] = form
    sim = gw.Simulation(c)
    t0 = time.perf_counter()
    sim.run(progress=False)
    p = sim.probes
    imp = impulse_per_period(p["time"], p["tank.p0"], 1.5, 4.5)["impulses"]
    return {"impulse per period": float(np.mean(imp)), "periods": len(imp), "steps": sim.steps,
            "wall s": time.perf_counter() - t0}


def lobovsky(form: str, spacing: float):
    c = json.loads((ROOT / "lobovsky_2d" / "case.json").read_text())
    c["resolution"]["spacing"] = spacing
    c.setdefault("pressure_solver", {})["wall_neumann"] = form
    sim = gw.Simulation(c)
    t0 = time.perf_counter()
    sim.run(progress=False)
    p = sim.probes
    t = np.asarray(p["time"])
    out = {"steps": sim.steps, "wall s": time.perf_counter() - t0}
    for k, sensor in (("p0", 1), ("p1", 2)):  # the validation's window and measures
        s = pressure_peak_and_impulse(t, np.asarray(p[k]), (0.35, 0.6))
        out[f"sensor {sensor} impulse"] = s["impulse"]
        out[f"sensor {sensor} peak"] = s["peak"]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, nargs="+", default=[0.01, 0.005])
    ap.add_argument("--cases", nargs="+", default=["kishiev", "lobovsky"])
    a = ap.parse_args()
    for case in a.cases:
        for h in a.spacing:
            for form in ("taylor", "second_order"):
                r = (kishiev if case == "kishiev" else lobovsky)(form, h)
                print(case, f"{h * 1000:g} mm", form, {k: round(v, 3) if isinstance(v, float) else v for k, v in r.items()},
                      flush=True)


if __name__ == "__main__":
    main()
