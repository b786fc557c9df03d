"""The free-falling wedge (cases/wedge_entry_2d) under numerical variants: the RMS of its speed off
the experiment (Yettou et al. 2006) and the BEM (Zhao & Faltinsen 1993) over the first 20 ms, and
its speed at 5, 10, 15 and 20 ms. Variants are JSON objects of case sections merged into the case
(nested dicts key by key), as in benchmarks/peers.

    python research/wedge_numerics.py [--spacings 0.01 0.005] \
        [--variant NAME JSON] ...

    e.g. --variant no_correction '{"reordering": {"density_correction": 0}}'
"""
from __future__ import annotations

import argparse
import copy
import json
import time
from pathlib import Path

import numpy as np

import greenwater as gw
from greenwater.validation import cases


def merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


CASE_DIR = Path(__file__).resolve().parents[1] / "cases" / "wedge_entry_2d"


def reference(name: str) -> np.ndarray:
    return np.genfromtxt(CASE_DIR / name, delimiter=",", comments="#", skip_header=1)


def run(spacing: float, variant: dict) -> dict:
    case = merge(cases.load("wedge_entry_2d"), variant)
    case["resolution"]["spacing"] = spacing
    case.pop("output", None)
    sim = gw.Simulation(case, base_dir=str(CASE_DIR), name="wedge_numerics")
    wedge = sim.bodies["wedge"]
    t, v = [0.0], [-float(wedge.velocity[1])]
    t0 = time.perf_counter()
    while sim.time < 0.02 - 1e-12:
        sim.step(0.02 - sim.time)
        t.append(sim.time)
        v.append(-float(wedge.velocity[1]))
    wall = time.perf_counter() - t0
    t, v = np.asarray(t), np.asarray(v)
    out = {"steps": sim.steps, "wall_s": wall}
    for name, file in (("experiment", "yettou2006_wedge_freefall_velocity_exp.csv"),
                       ("bem", "zhao_faltinsen1993_BEM_wedge_freefall_velocity.csv")):
        ref = reference(file)
        m = ref[:, 0] <= 20.0
        out[name] = float(np.sqrt(np.mean((np.interp(ref[m, 0] * 1e-3, t, v) - ref[m, 1]) ** 2)))
    out["v"] = [float(np.interp(x, t, v)) for x in (0.005, 0.01, 0.015, 0.02)]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spacings", type=float, nargs="+", default=[0.01, 0.005])
    ap.add_argument("--variant", nargs=2, action="append", metavar=("NAME", "JSON"), default=None)
    a = ap.parse_args()
    variants = a.variant or [("default", "{}")]
    exp = reference("yettou2006_wedge_freefall_velocity_exp.csv")
    print("experiment v(5, 10, 15, 20 ms):", " ".join(f"{np.interp(x, exp[:, 0], exp[:, 1]):.2f}" for x in (5, 10, 15, 20)))
    for spacing in a.spacings:
        for name, text in variants:
            r = run(spacing, json.loads(text))
            print(f"{name} {1000 * spacing:g} mm: RMS off experiment {r['experiment']:.3f} m/s, off BEM {r['bem']:.3f}, "
                  f"v(5, 10, 15, 20 ms) {' '.join(f'{x:.2f}' for x in r['v'])}, {r['steps']} steps, {r['wall_s']:.0f} s",
                  flush=True)


if __name__ == "__main__":
    main()
