#!/usr/bin/env python3
"""Grid convergence of the interFoam dam-break front (standard library + numpy).

Reads front.csv files written by dam_break.py (or the copies in
cases/dam_break_2d/reference/), interpolates x_front/a, x_front_any/a and h/a
linearly onto a common T grid (default T = 0.4 ... 2.8 every 0.05) and prints
the RMS and largest differences between successive resolutions, the observed
order log2(RMS_coarse / RMS_fine) for halved cells, and a table at chosen T.

Example::

    python benchmarks/peers/openfoam/convergence.py \\
        cases/dam_break_2d/reference/interfoam_a1m_20.csv \\
        cases/dam_break_2d/reference/interfoam_a1m_40.csv \\
        cases/dam_break_2d/reference/interfoam_a1m_80.csv
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

COLUMNS = ("x_front_over_a", "x_front_any_over_a", "height_over_a")


def read_front(path: Path) -> dict[str, np.ndarray]:
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.asarray(data[name], dtype=float) for name in data.dtype.names}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("csv", nargs="+", type=Path, help="front.csv files, coarse to fine")
    p.add_argument("--t-min", type=float, default=0.4)
    p.add_argument("--t-max", type=float, default=2.8)
    p.add_argument("--dt", type=float, default=0.05)
    p.add_argument("--table-T", type=str, default="0.5,1,1.5,2,2.5,2.8",
                   help="comma-separated T values for the table")
    args = p.parse_args(argv)

    # label a run by its file name, or by its directory for dam_break.py's DIR/front.csv
    runs = [(path.parent.name if path.stem == "front" else path.stem, read_front(path))
            for path in args.csv]
    grid = np.arange(args.t_min, args.t_max + 0.5 * args.dt, args.dt)
    interp = [{c: np.interp(grid, r["T"], r[c]) for c in COLUMNS} for _, r in runs]

    print(f"common T grid: {grid[0]:.2f} ... {grid[-1]:.2f}, {grid.size} points")
    for c in COLUMNS:
        print(f"\n{c}")
        prev_rms = None
        for k in range(1, len(runs)):
            d = interp[k][c] - interp[k - 1][c]
            rms = math.sqrt(float(np.mean(d ** 2)))
            line = (f"  {runs[k - 1][0]} -> {runs[k][0]}: RMS {rms:.4f}, "
                    f"max |diff| {float(np.max(np.abs(d))):.4f}, mean {float(np.mean(d)):+.4f}")
            if prev_rms is not None and rms > 0:
                line += f", observed order log2(RMS ratio) {math.log2(prev_rms / rms):.2f}"
            print(line)
            prev_rms = rms

    table_t = [float(v) for v in args.table_T.split(",")]
    print("\nT      " + "  ".join(f"{name:>28s}" for name, _ in runs))
    print("       " + "  ".join(f"{'x_front  x_any   h':>28s}" for _ in runs))
    for t in table_t:
        cells = []
        for _, r in runs:
            vals = [float(np.interp(t, r["T"], r[c])) for c in COLUMNS]
            cells.append(f"{vals[0]:8.4f} {vals[1]:7.4f} {vals[2]:7.4f}")
        print(f"{t:5.2f}  " + "  ".join(f"{s:>28s}" for s in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
