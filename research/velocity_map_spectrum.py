"""Spectrum of one pressure step acting on the velocity, in a walled box (thesis §3.6.3-3.6.4).

`projection_spectrum.py` looks at the divergence only. Here the whole step is a linear map of the
fluid velocities, u -> M u with

    M = I - G L^-1 R S,    S u = a D u at the source rows, b n.u_parent at the wall rows,

where a = lambda_F dt (3.65, 3.70) and b = lambda_v, the velocity feedback of (3.74) at the rate
lambda_v / dt. An eigenvalue of modulus above 1 is a velocity mode the step amplifies. The source
rows' divergence can be

- `divergence`: (3.23), the solver's, with the boundary points at rest (the wall seen as a jump);
- `fluid-only`: (3.23) over the fluid neighbours only (the wall not seen);
- `adjoint`: -G^T, the negative adjoint of the gradient with the boundary pressures eliminated
  through their (zero-valued) wall rows, the divergence of an exact projection.

    python research/velocity_map_spectrum.py [m] [--jitter X]

Measured (m = 12, free surface on top), largest |eigenvalue|
at a = 0.15 / 1:
- the solver's (no source within one spacing of a wall): 1.0008 / 1.0056, the modes just under
  the free surface, not at the walls;
- the source in the wall band too: 1.028 / 1.19 (walls and corners); with the feedback b = a
  1.0037 / 1.025;
- fluid-only divergence in the band: 1.020 / 1.13;
- adjoint divergence everywhere: 1.0000 (no mode grows), but it is not consistent: on a
  divergence-free field that meets the walls it gives up to 14 1/s in the wall band at m = 24 (the
  solver's: 2.7, from the no-slip jump) and 1.4 in the interior within 2h of a boundary.
- in the band half (3.23), half adjoint: 1.0009 / 1.0057, as the solver's, with a band error of
  2.6 1/s against 1.0 for (3.23) and 4.4 for the adjoint (m = 12); in the flow (over the fluid
  points only, 1.0009 / 1.0058 here) the noise rose to ~2 kPa.
In the Lobovsky flow the band source blew up, with the feedback b = lambda_F dt and without it
(docs/decisions/007-no-damping-source-in-the-wall-band.md).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from projection_spectrum import assemble  # noqa: E402

from greenwater import _core  # noqa: E402


def source_operators(p: dict) -> dict:
    """Divergence operators (fluid rows, acting on the 2 nf fluid velocity components)."""
    A, G, D, nf, n = p["A"], p["G"], p["D"], p["nf"], p["n"]
    fl, bd = np.arange(nf), np.arange(nf, n)
    # boundary pressures from their wall rows with a zero value: p_b = -A_bb^-1 A_bf p_f
    eliminate = -np.linalg.solve(A[np.ix_(bd, bd)], A[np.ix_(bd, fl)])
    adjoint = -(G[:, fl] + G[:, bd] @ eliminate).T
    m = int(round(np.sqrt(nf)))
    fluid_ops = _core.Operators2d(np.ascontiguousarray(p["xf"]), 2.4 / m, "spiked", "openmp")
    fluid_only = np.zeros((nf, 2 * nf))
    for j in range(nf):
        for c in range(2):
            u = np.zeros((nf, 2))
            u[j, c] = 1
            fluid_only[:, 2 * j + c] = fluid_ops.divergence(u, "spiked")
    return {"divergence": D[:nf], "adjoint": adjoint, "fluid-only": fluid_only}


def wall_distance(p: dict) -> np.ndarray:
    xf = p["xf"]
    return np.min([np.abs(xf[:, ax] - c) for ax, c, _ in p["walls"]], axis=0)


def velocity_map(p: dict, a: float, b: float, band: float, source: np.ndarray,
                 band_source: np.ndarray | None = None) -> np.ndarray:
    """M for damping a = lambda_F dt, feedback b; no source within `band` spacings of a wall, or
    `band_source`'s rows there."""
    A, R, G, kind, nf, n = p["A"], p["R"], p["G"], p["kind"], p["nf"], p["n"]
    m = int(round(np.sqrt(nf)))
    near = wall_distance(p) < band / m
    rows = source.copy()
    rows[near] = 0 if band_source is None else band_source[near]
    S = np.zeros((n, 2 * nf))
    interior = kind[:nf] == 0
    S[:nf][interior] = a * rows[interior]
    for q in range(nf, n):
        if kind[q] == 2:  # a wall row (3.74): b n.u_parent
            j = p["parent"][q]
            S[q, 2 * j:2 * j + 2] = b * p["normal"][q]
    return np.eye(2 * nf) - G @ np.linalg.solve(A, R @ S)


def largest(M: np.ndarray) -> float:
    return float(np.abs(np.linalg.eigvals(M)).max())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("m", type=int, nargs="?", default=12)
    ap.add_argument("--jitter", type=float, default=0.0)
    args = ap.parse_args(argv)
    p = assemble(args.m, True, jitter=args.jitter)
    ops = source_operators(p)
    print(f"{args.m}x{args.m} points, free surface on top; largest |eigenvalue| of the velocity map")
    for a in (0.15, 1.0):
        print(f"a = lambda_F dt = {a}:")
        print(f"  solver (no source in the wall band)      {largest(velocity_map(p, a, 0, 1, ops['divergence'])):.4f}")
        print(f"  source in the band                       {largest(velocity_map(p, a, 0, 0, ops['divergence'])):.4f}")
        print(f"  source in the band, feedback b = a       {largest(velocity_map(p, a, a, 0, ops['divergence'])):.4f}")
        print(f"  fluid-only divergence in the band        "
              f"{largest(velocity_map(p, a, 0, 1, ops['divergence'], ops['fluid-only'])):.4f}")
        print(f"  adjoint divergence everywhere            {largest(velocity_map(p, a, 0, 0, ops['adjoint'])):.4f}")
        half = 0.5 * (ops["divergence"] + ops["adjoint"])
        print(f"  half (3.23), half adjoint in the band    {largest(velocity_map(p, a, 0, 1, ops['divergence'], half)):.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
