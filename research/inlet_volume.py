"""The inlet wave tank's fluid volume and its inlet's ledger over time (docs/decisions/035).

Runs cases/wave_tank_2d/case_inlet.json through ``greenwater.validation.cases.wave_tank`` and
prints the volume averaged over the wave period before each of the given times (per cent of the
initial), the inlet's net points (made less removed) against the far field's inflow, and the wave
figures (first-harmonic height against the target's, mean level, phase speed, reflection).

    OMP_NUM_THREADS=1 python research/inlet_volume.py --spacing 0.04 --until 24 --out /tmp/inlet
"""
import argparse
import csv
from pathlib import Path

import numpy as np

from greenwater.validation import cases


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.04, help="point spacing [m]")
    ap.add_argument("--until", type=float, default=24.0, help="end time [s]")
    ap.add_argument("--times", type=float, nargs="+", default=[2, 8, 16, 24], help="times of the period averages [s]")
    ap.add_argument("--period", type=float, default=1.6, help="the case's wave period [s] (averaging window)")
    ap.add_argument("--out", type=Path, default=Path("results/research/inlet_volume"))
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    f = cases.wave_tank(a.out, spacing=a.spacing, until=a.until, file="case_inlet.json")
    with open(next(a.out.rglob("log.csv")), encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["time"]) for r in rows])
    v = np.array([float(r["volume"]) for r in rows])
    period = a.period
    for tc in a.times:
        m = (t > tc - period) & (t <= tc)
        if m.any():
            print(f"volume, period before {tc:g} s: {100 * (v[m].mean() / v[0] - 1):+.3f} %")
    print(f"largest volume change {100 * f['volume_drift_max']:.2f} %; inlet net points {f['inlet_net_points']:+d} "
          f"against the far field's inflow {f['inlet_far_field_points']:+.1f}")
    print(f"height (first harmonic against the target's) probes {100 * f['height_deviation_mean']:+.1f} % "
          f"(largest {100 * f['height_deviation_max']:.1f} %), mass {100 * f['mass_height_deviation_mean']:+.1f} %; "
          f"mean level {1000 * f['mass_level_mean_m']:+.1f} mm; phase speed {100 * f['phase_speed_error_fenton']:+.2f} %; "
          f"reflection {f['reflection_coefficient']:.3f}")


if __name__ == "__main__":
    main()
