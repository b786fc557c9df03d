#!/usr/bin/env python3
"""CPU-versus-GPU parity of every operator: runs each on the OpenMP and the CUDA backend on the
same clouds (2D/3D, float32/float64, regular and scattered) and compares.

    python tests/gpu/check_cuda_parity.py [--require-gpu] [--points N]

Exit 0 when every result agrees within tolerance (or, without --require-gpu, when there is no
CUDA device: then it says so and checks nothing); 1 on a mismatch; 2 if a GPU was required
but none is usable. Tolerances: the two backends run the same kernels in the same order
per point, so they differ only by floating-point contraction (FMA) on the device: relative
1e-9 (float64) and 1e-3 (float32) of each result's scale.
"""

from __future__ import annotations

import argparse
import sys
import warnings

import numpy as np

import greenwater as gw


def clouds(n_points: int):
    rng = np.random.default_rng(42)
    for dim in (2, 3):
        n = int(round(n_points ** (1.0 / dim)))
        dx = 1.0 / n
        grid = np.stack(np.meshgrid(*[np.arange(n) * dx] * dim, indexing="ij"), -1).reshape(-1, dim)
        for c in (0.0, 0.6):
            x = grid + rng.uniform(-1, 1, grid.shape) * c * dx / 2
            for dtype in (np.float64, np.float32):
                yield dim, c, dtype, x.astype(dtype), 2.7 * dx


def results(ops: gw.Operators, x: np.ndarray) -> dict[str, np.ndarray]:
    xd = x.astype(np.float64)
    f = (np.sin(3 * xd[:, 0]) * np.cos(2 * xd[:, 1]) + xd.sum(axis=1) ** 2).astype(x.dtype)
    u = np.ascontiguousarray(np.stack([np.roll(xd, k, axis=1)[:, 0] * xd[:, -1] for k in range(x.shape[1])], 1), dtype=x.dtype)
    at = np.ascontiguousarray(x[::7] + 0.1 / len(x) ** (1 / x.shape[1]))
    out = {
        "renormalisation": ops.renormalisation(),
        "offset": ops.offset(),
        "neighbourhood_volume": ops.neighbourhood_volume(),
        "gradient": ops.gradient(f),
        "jacobian": ops.gradient(u),
        "divergence": ops.divergence(u),
        "curl": ops.curl(u),
        "interpolate": ops.interpolate(f, at),
    }
    for variant in gw.LAPLACIANS:
        out[f"laplacian_{variant}"] = ops.laplacian(f, variant)
    out["laplacian_vector"] = ops.laplacian(u, "sum")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--require-gpu", action="store_true", help="fail (exit 2) when no CUDA device is usable")
    p.add_argument("--points", type=int, default=40000, help="points per cloud (default 40000)")
    args = p.parse_args(argv)
    if "cuda" not in gw.backends():
        print(f"no usable CUDA backend: {gw.build_info()['cuda_device']}; compiled: {gw.build_info()['compiled_backends']}")
        return 2 if args.require_gpu else 0
    print(f"CUDA device: {gw.build_info()['cuda_device']}")
    failures = 0
    warnings.simplefilter("ignore", gw.GreenwaterWarning)
    for dim, c, dtype, x, h in clouds(args.points):
        cpu = results(gw.Operators(x, h, backend="openmp"), x)
        gpu = results(gw.Operators(x, h, backend="cuda"), x)
        rtol = 1e-9 if dtype == np.float64 else 1e-3
        for name in cpu:
            a, b = cpu[name], gpu[name]
            finite = np.isfinite(a)
            same_nan = np.array_equal(finite, np.isfinite(b))
            scale = max(float(np.abs(a[finite]).max(initial=0.0)), 1e-30)
            diff = float(np.abs(a[finite] - b[finite]).max(initial=0.0)) / scale
            ok = same_nan and diff <= rtol
            failures += not ok
            print(f"{'ok  ' if ok else 'FAIL'} {dim}D c={c:.1f} {np.dtype(dtype).name:8s} {name:24s} max rel diff {diff:.2e}")
    print(f"{failures} mismatches")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
