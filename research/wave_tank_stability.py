"""The numerical wave tank (cases/wave_tank_2d) where methods fail: the CFL number of the adaptive
step (integration.time_step.cfl, default 1.8), fixed steps of 2, 4 and 8 times the adaptive one, and a
wave near breaking (H / lambda ~ 0.12), at a coarse spacing. Prints, per run, whether it reached the end, the wave height against the target at
the probes 1-3 m, the largest volume change and the steps taken.

    python research/wave_tank_stability.py [--spacing 0.04] [--until 12] [--output DIR]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from greenwater.validation import cases

RUNS = {
    "cfl 1.0": {"integration": {"time_step": {"cfl": 1.0}}},
    "cfl 1.8 (default)": {},
    "cfl 2.0": {"integration": {"time_step": {"cfl": 2.0}}},
    # the adaptive step is set by the acceleration bound here, 20 ms at 40 mm: CFL 0.6 by the fastest
    # point (~1.3 m/s once the waves are developed), so the CFL factor does not change it; fixed
    # steps of about 2, 4 and 8 times it are CFL 1.1, 2.2 and 4.4 by that speed
    "fixed dt 35 ms": {"integration": {"time_step": {"mode": "fixed", "fixed": 0.035}}},
    "fixed dt 70 ms": {"integration": {"time_step": {"mode": "fixed", "fixed": 0.07}}},
    "fixed dt 140 ms": {"integration": {"time_step": {"mode": "fixed", "fixed": 0.14}}},
    "H = 0.45 m (H/lambda 0.12)": {"patches": {"piston": {"wavemaker": {"height": 0.45}}}},
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spacing", type=float, default=0.04)
    ap.add_argument("--until", type=float, default=12.0)
    ap.add_argument("--output", default="results/wave_tank_stability")
    ap.add_argument("--only", nargs="+", default=None, help="run only these rows (their names above)")
    a = ap.parse_args()
    out = Path(a.output)
    out.mkdir(parents=True, exist_ok=True)
    for i, (name, over) in enumerate(RUNS.items()):
        if a.only and name not in a.only:
            continue
        r = cases.wave_tank(out, spacing=a.spacing, until=a.until, overrides=over, tag_suffix=f"_run{i}")
        print(f"{name}: reached {r['time_reached_s']:.2f} s ({r['stopped'] or 'ran to the end'}), {r['steps']} steps, "
              f"height at 1-3 m {100 * r['height_deviation_mean']:+.1f} % (largest {100 * r['height_deviation_max']:.1f} %), "
              f"volume {100 * r['volume_drift_max']:.2f} %", flush=True)


if __name__ == "__main__":
    main()
