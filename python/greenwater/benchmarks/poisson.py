"""Benchmark of the boundary-value-problem operator and the Krylov solvers (thesis §3.6, §5.1.2.5).

    greenwater bench poisson [--sizes 1e5 3e5 1e6] [--dims 2 3] [--repeats 5] [--json PATH]

For a Dirichlet Poisson problem on a scattered unit square / cube (c = 60 %, h = 2.7Δ in 2D,
2.0Δ in 3D, sum Laplacian) it prints, per size:

* the product y = A x: rows per second and achieved memory bandwidth of the *stored* operator
  (coefficients aligned with the neighbour lists, the default), the *matrix-free* one (every
  coefficient re-evaluated from the cloud), our CSR product, and ``scipy.sparse`` on the same
  matrix — all timed as medians of ``--repeats`` products in the same run; ratios against scipy;
* Krylov time-to-solution per unknown (BiCGStab and QMRCGStab, Jacobi, tol 1e-8) and the
  iteration count.

Traffic model (compulsory bytes of one product, everything read once): stored: offsets 4 B and
x, y, the row scale and shift (4 reals) per row, plus index 4 B + coefficient 1 real per entry;
CSR: offsets 4 B, x and y per row, index 4 B + value 1 real per entry; matrix-free: offsets,
x, y, positions (d reals), B_i o_i (d), three row scalars and the gradient term (d) per row,
index 4 B per entry. Bandwidth = bytes / median time, compared with a STREAM triad.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
import warnings

import numpy as np

import greenwater as gw
from greenwater import _core


def _cloud(n_target: int, dim: int, seed: int = 1):
    spacing = 1.0 / round(n_target ** (1.0 / dim))
    return gw.clouds.fill(gw.clouds.unit_box(dim), spacing, scatter=0.6, seed=seed)


def _median_seconds(fn, repeats: int) -> float:
    fn()  # warm-up
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return float(np.median(t))


def run_case(n_target: int, dim: int, repeats: int, solve: bool) -> dict:
    import scipy.sparse  # noqa: F401  (the comparison)

    h_over = 2.7 if dim == 2 else 2.0
    cloud = _cloud(n_target, dim)
    x = cloud.points
    n = len(x)
    u = np.sin(3 * x[:, 0]) * np.cos(2 * x[:, 1])
    rhs = np.where(cloud.interior, 1.0, u)
    real = 8
    t0 = time.perf_counter()
    stored = gw.PoissonProblem(x, h_over * cloud.spacing, cloud.boundary, storage="stored")
    setup_stored = time.perf_counter() - t0
    free = gw.PoissonProblem(x, h_over * cloud.spacing, cloud.boundary, storage="matrix_free", operators=stored.operators)
    entries = int(stored.operators.neighbours()[0][-1])
    t_stored = stored.time_apply(assembled=False, repeats=repeats)
    t_free = free.time_apply(assembled=False, repeats=repeats)
    t_csr = stored.time_apply(assembled=True, repeats=repeats)
    a = stored.matrix()
    v = np.random.default_rng(0).standard_normal(n)
    t_scipy = _median_seconds(lambda: a @ v, repeats)
    bytes_stored = n * (4 + 4 * real) + entries * (4 + real)
    bytes_csr = n * (4 + 2 * real) + a.nnz * (4 + real)
    bytes_free = n * (4 + (2 + 3 + 3 * dim) * real) + entries * 4
    out = {
        "dim": dim, "points": n, "neighbour_entries": entries, "matrix_nonzeros": int(a.nnz), "setup_s": setup_stored,
        "apply": {
            "stored": {"seconds": t_stored, "rows_per_s": n / t_stored, "GB_per_s": bytes_stored / t_stored / 1e9},
            "matrix_free": {"seconds": t_free, "rows_per_s": n / t_free, "GB_per_s": bytes_free / t_free / 1e9},
            "csr": {"seconds": t_csr, "rows_per_s": n / t_csr, "GB_per_s": bytes_csr / t_csr / 1e9},
            "scipy": {"seconds": t_scipy, "rows_per_s": n / t_scipy, "GB_per_s": bytes_csr / t_scipy / 1e9},
        },
    }
    if solve:
        out["solve"] = {}
        for method in ("bicgstab", "qmrcgstab"):
            sol = stored.solve(rhs, solver=method, tol=1e-8, max_iterations=5000, raise_on_failure=False)
            out["solve"][method] = {
                "iterations": sol.iterations, "converged": sol.converged, "seconds": sol.seconds,
                "us_per_unknown": sol.seconds / n * 1e6,
            }
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="greenwater bench poisson", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sizes", type=float, nargs="+", default=[1e5, 3e5, 1e6])
    p.add_argument("--dims", type=int, nargs="+", default=[2, 3], choices=[2, 3])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--no-solve", action="store_true", help="skip the Krylov time-to-solution")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--json", default="results/bench_poisson.json")
    args = p.parse_args(argv)
    if args.threads:
        gw.set_num_threads(args.threads)
    warnings.simplefilter("ignore", gw.GreenwaterWarning)
    stream = _core.stream_triad_bandwidth(1 << 25, 5) / 1e9
    print(f"greenwater {gw.__version__}, {gw.num_threads()} OpenMP threads, STREAM triad {stream:.1f} GB/s")
    print(f"{'dim':>3} {'points':>9} {'kind':>12} {'ms':>9} {'Mrows/s':>9} {'GB/s':>7} {'%STREAM':>8} {'vs scipy':>9}")
    results = []
    for dim in args.dims:
        for size in args.sizes:
            r = run_case(int(size), dim, args.repeats, not args.no_solve)
            results.append(r)
            scipy_t = r["apply"]["scipy"]["seconds"]
            for kind, a in r["apply"].items():
                print(f"{dim:>3} {r['points']:>9} {kind:>12} {a['seconds'] * 1e3:>9.3f} {a['rows_per_s'] / 1e6:>9.1f} "
                      f"{a['GB_per_s']:>7.2f} {100 * a['GB_per_s'] / stream:>7.0f}% {scipy_t / a['seconds']:>8.2f}x")
            for method, s in r.get("solve", {}).items():
                print(f"{dim:>3} {r['points']:>9} {method:>12} {s['seconds']:>8.3f}s {s['iterations']:>5} iterations "
                      f"{s['us_per_unknown']:.2f} us/unknown{'' if s['converged'] else ' (not converged)'}")
    report = {
        "machine": {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(), "threads": gw.num_threads(),
                    "stream_triad_GB_per_s": stream},
        "build": gw.build_info(), "results": results,
    }
    if args.json:
        os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=2)
        print(f"wrote {args.json}")
    return 0
