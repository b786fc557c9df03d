"""Ensemble of Lobovsky 2D runs: impact noise, oscillation index and impulse over N realisations.

The flow is chaotic at impact, so one run's noise says little about a change to the solver. This
script runs the Lobovsky H = 300 mm case (thesis §5.4.2) N times, the runs differing by a normal
initial velocity noise of 1e-4 m/s (run 0 has none), and prints the medians (and ranges) of
sensor 1's noise (`compare.signal_noise` over 0.43-0.50 s: rms off a 2 ms running mean), oscillation
index and impulse over 0.35-0.6 s. Variants are JSON objects: case sections merged into the case,
plus "settings" applied over the solver settings (core_settings: names of `_core.SolverSettings`).

    python research/lobovsky_ensemble.py [--spacing 0.005] [--runs 5] \
        [--variant NAME JSON] ...

    e.g. --variant clearance_0.4 '{"settings": {"wall_clearance": 0.4}}'

Measured, 5 runs at 5 mm, 2 threads, about
20 s a run: the default gives median noise 251 Pa (197-602), wall clearance 0.4 gives 619 Pa
(229-2223); the experiment's record gives 6 Pa.
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

import greenwater as gw
from greenwater.validation import cases, compare


def run_once(spacing: float, variant: dict, seed: int) -> dict | None:
    case = cases.load("lobovsky_2d")
    case["resolution"]["spacing"] = spacing
    for section, values in variant.items():
        if section != "settings":
            case.setdefault(section, {}).update(values)
    sim = gw.Simulation(case, name="lobovsky_ensemble", core_settings=variant.get("settings", {}))
    u = np.zeros_like(np.asarray(sim.positions))
    if seed:
        u += np.random.default_rng(seed).normal(0.0, 1e-4, u.shape)
    sim.set_velocities(u)
    t0 = time.perf_counter()
    try:
        sim.run(until=0.6, progress=False)
    except RuntimeError as e:
        print(f"  run {seed}: stopped ({e})", flush=True)
        return None
    t, p = np.asarray(sim.probes["time"]), np.asarray(sim.probes["p0"])
    stats = compare.pressure_peak_and_impulse(t, p, (0.35, 0.6))
    p2 = np.asarray(sim.probes["p1"])
    level = 0.25 * _experimental_peak()  # arrival: the first rise through a quarter of it (cases.lobovsky)
    return {"noise": compare.signal_noise(t, p, (0.43, 0.5)), "late": compare.signal_noise(t, p, (0.5, 0.6)),
            "late2": compare.signal_noise(t, p2, (0.5, 0.6)), "index": compare.oscillation_index(t, p, (0.35, 0.6)),
            "impulse": stats["impulse"], "peak": stats["peak"], "steps": sim.steps, "wall": time.perf_counter() - t0,
            "impact": compare.first_crossing(t, p, level, (0.35, 0.6))}


def _experimental_peak() -> float:
    from greenwater.validation import reference

    te, pe = reference.lobovsky_pressure(1)
    return compare.pressure_peak_and_impulse(te, pe, (0.35, 0.6))["peak"]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.005)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--variant", nargs=2, action="append", metavar=("NAME", "JSON"), default=None)
    a = ap.parse_args(argv)
    variants = [(name, json.loads(text)) for name, text in (a.variant or [("default", "{}")])]
    print(f"Lobovsky 2D, spacing {a.spacing:g} m, {a.runs} runs per variant; sensor 1, medians (range)")
    for name, variant in variants:
        runs = []
        for seed in range(a.runs):  # each run reported as it ends, so a cut-off ensemble keeps what it had
            r = run_once(a.spacing, variant, seed)
            if r is None:
                continue
            runs.append(r)
            print(f"  {name} run {seed}: noise {r['noise']:.0f} Pa, after {r['late']:.0f}, impulse {r['impulse']:.0f} Pa s, "
                  f"impact {r['impact']:.4f} s, "
                  f"peak {r['peak']:.0f} Pa, {r['steps']} steps, {r['wall']:.0f} s", flush=True)
        if not runs:
            print(f"{name}: every run stopped")
            continue
        col = {k: np.array([r[k] for r in runs]) for k in runs[0]}
        print(f"{name}: {len(runs)}/{a.runs} ran; noise {np.median(col['noise']):.0f} Pa "
              f"({col['noise'].min():.0f}-{col['noise'].max():.0f}), after the impact (0.5-0.6 s) "
              f"{np.median(col['late']):.0f} ({col['late'].min():.0f}-{col['late'].max():.0f}), sensor 2 "
              f"{np.median(col['late2']):.0f}, index {np.median(col['index']):.1f}, "
              f"impulse {np.median(col['impulse']):.0f} Pa s, peak {np.median(col['peak']):.0f} Pa, "
              f"impact {np.nanmedian(col['impact']):.4f} s ({np.nanmin(col['impact']):.4f}-{np.nanmax(col['impact']):.4f}; "
              f"experiment 0.4276), steps {np.median(col['steps']):.0f}, {np.median(col['wall']):.0f} s a run", flush=True)


if __name__ == "__main__":
    main()
