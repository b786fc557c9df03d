"""Throughput of the neighbour search and of the operators: ``greenwater bench operators``.

``greenwater bench operators [--sizes N ...] [--dims 2 3] [--dtype float64|float32|both]
[--repeats 5] [--threads T] [--h2d 2.7] [--h3d 2.0] [--scipy-method pairs|ball_point]
[--seed 0] [--json results/bench_operators.json]``

Clouds. Each size N asks for a lattice of n = round(N^(1/d)) points per axis and spacing
Δ = 1/n on [0, 1)^d, every point shifted by e_i c Δ / 2 with e_i uniform in [-1, 1]^d and
c = 30 % (thesis §5.1.1.2). The compact radius is h = 2.7 Δ in 2D (about 20 neighbours a
point) and h = 2.0 Δ in 3D (about 30). Every cloud is timed in two memory layouts holding
the same points: randomly permuted (the worst case for locality) and sorted along a Morton
curve (``greenwater.morton_order`` with cells of size h); the ratio of the two times is the
effect of the memory layout.

Timings are wall-clock medians of ``--repeats`` runs (the garbage collector paused), with
the default OpenMP thread count unless ``--threads`` is given. Runs that are compared are
interleaved, round by round (our search and scipy's, the random and the Morton layout), so
that the slow phases of a noisy machine fall on all of them alike. No figure is checked
against a threshold: the benchmark reports, it does not assert.

* Neighbour search: ``_core.find_neighbours{2,3}{f,d}``, the C++ cell-grid search alone,
  returning CSR lists without self. It is compared in the same run, runs interleaved, with
  ``scipy.spatial.cKDTree``: tree construction plus, by default (``pairs``),
  ``query_pairs(r, output_type="ndarray")`` expanded into symmetric CSR lists with
  ``scipy.sparse.csr_matrix``: the fastest way we found to get every point's neighbour
  list from scipy (``query_pairs`` takes no ``workers``: it runs on one thread). The
  alternative, ``ball_point``, times ``query_ball_point(points, r, return_sorted=False,
  workers=T)`` on T threads; its lists include the point itself and are Python lists,
  not converted to arrays (which favours scipy). scipy counts a neighbour at distance
  <= r, greenwater at distance < r: the same lists for these clouds (a tie has probability
  zero). scipy builds its tree in float64 whatever the dtype.
* Operators (``greenwater.Operators``, default weighting ``wendland_c2``): the gradient
  (3.10) of a scalar field and the divergence (3.23) of a vector field with cached stencils;
  every Laplacian of ``greenwater.LAPLACIANS`` *cold*, from scratch as a first call
  (``Operators.time_laplacian`` with one repeat a run, timed in C++: stencils, the gradient
  it needs and the Laplacian) and *cached*, ``Operators.laplacian`` called again once its
  stencils exist (timed from Python, the wrapper's checks and allocations included).

Bandwidth. The machine's sustainable bandwidth is a STREAM triad over three arrays of
2^25 doubles (``_core.stream_triad_bandwidth``, median of 5, 24 bytes an element). Each
timing is turned into an achieved bandwidth through a model of its *compulsory* traffic:
every array a pass needs is read or written exactly once, as if caches held every
neighbour's data while it is needed (so a randomly ordered cloud, whose neighbours come
from anywhere in memory, falls far short of it), write-allocate not counted (as in STREAM).
With R = sizeof(Real), d the dimension, N points and E list entries, one pass over the CSR
lists moves the offsets 4(N + 1), the indices 4E and the positions d R N bytes, and each
pass adds per point:

=================  ===============================================  ====================
pass               arrays besides the lists and the positions       bytes per point
=================  ===============================================  ====================
neighbour search   none (positions in, lists out)                   0
stencil            out: B_i, o_i, B_i o_i, 1/omega_i, flag          (d^2 + 2d + 1) R + 1
gradient           in: f, B_i, 1/omega_i; out: grad f               (d^2 + d + 2) R
divergence         in: u, B_i, 1/omega_i; out: div u                (d^2 + d + 2) R
sum Laplacian      in: f; out: lap f, flag                          2 R + 1
naive, basic inv.  in: f, grad f; out: lap f, flag                  (d + 2) R + 1
full inverse       in: f, grad f, B_i, 1/omega_i; out: lap f, flag  (d^2 + d + 3) R + 1
SPH density        out: number density                              R
SPH Laplacian      in: f, density; out: lap f, flag                 3 R + 1
=================  ===============================================  ====================

A cached gradient or divergence is one pass; a cached Laplacian is its own pass, after a
gradient pass for the naive and both inverse versions, after a density pass for SPH; a
cold Laplacian adds a stencil pass, except the sum version (which gathers its B_i o_i in
its own pass) and SPH (which needs none). The scipy search is credited with the same bytes
as ours (the same lists out of the same positions). The model follows the kernels of
``cpp/include/greenwater/kernels/`` (``_LAPLACIAN_PASSES``) and must change with them.

Output: a table per dimension, precision and size on stdout, and ``--json`` (default
``results/bench_operators.json``) with every figure, the settings and the machine (CPU
model, cores, memory, numpy and scipy versions, ``greenwater.build_info()``).
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import statistics
import time
import warnings
from datetime import datetime, timezone
from functools import partial
from pathlib import Path

import numpy as np
import scipy
from scipy.sparse import csr_matrix
from scipy.spatial import cKDTree

import greenwater as gw
from greenwater import _core

SCATTER = 0.3
"""c of the clouds: every coordinate shifted by up to c Δ / 2."""
DEFAULT_SIZES = (100_000, 300_000, 1_000_000)
DEFAULT_H_OVER_SPACING = {2: 2.7, 3: 2.0}
STREAM_DOUBLES = 2**25
"""Elements of each STREAM triad array: 256 MiB an array, far beyond any cache."""
STREAM_REPEATS = 5
ORDERS = ("random", "morton")
OPERATIONS = ("gradient", "divergence") + tuple(
    f"laplacian_{v}_{state}" for v in gw.LAPLACIANS for state in ("cold", "cached")
)
"""The operator timings of each cloud and ordering, as the results name them, in the order they run.

The order saves warm-up runs: the gradient's warm-up computes the stencil of the default
weighting, which the divergence shares, and each cold Laplacian runs just before its cached
one and leaves behind the stencils that the cached runs need."""
SCIPY_METHODS = {
    "pairs": "cKDTree + query_pairs(output_type='ndarray') -> symmetric CSR (scipy.sparse), 1 thread",
    "ball_point": "cKDTree + query_ball_point(return_sorted=False, workers={threads}), Python lists incl. self",
}
"""The scipy searches compared with, as printed ({threads}: the workers)."""

TRAFFIC_MODEL = """\
Traffic model: compulsory bytes, each array read or written once (R = sizeof(Real), d = dim,
N points, E list entries). Every pass over the lists: offsets 4(N+1) + indices 4E + positions dRN;
plus per point: search 0 | stencil B,o,Bo,1/w,flag (d^2+2d+1)R+1 | gradient f,B,1/w -> grad (d^2+d+2)R
| divergence u,B,1/w -> div (d^2+d+2)R | sum f -> lap,flag 2R+1 | naive/basic f,grad -> lap,flag
(d+2)R+1 | full f,grad,B,1/w -> lap,flag (d^2+d+3)R+1 | SPH density R, SPH f,density -> lap,flag 3R+1.
cached gradient/divergence: 1 pass; cached Laplacian: gradient + own pass (sum: own; SPH: density + own);
cold adds a stencil pass (not sum, SPH). scipy is credited with the search's bytes."""

_PASS_REALS = {
    "search": lambda d: 0,
    "stencil": lambda d: d * d + 2 * d + 1,
    "gradient": lambda d: d * d + d + 2,
    "divergence": lambda d: d * d + d + 2,
    "sum": lambda d: 2,
    "naive": lambda d: d + 2,
    "basic_inverse": lambda d: d + 2,
    "full_inverse": lambda d: d * d + d + 3,
    "density": lambda d: 1,
    "sph": lambda d: 3,
}
"""Reals per point that each pass moves besides the lists and the positions (see TRAFFIC_MODEL)."""
_PASS_FLAGS = {"stencil", "sum", "naive", "basic_inverse", "full_inverse", "sph"}
"""Passes that also write a one-byte stencil flag per point."""
_LAPLACIAN_PASSES = {
    "naive": ("gradient", "naive"),
    "sum": ("sum",),
    "basic_inverse": ("gradient", "basic_inverse"),
    "full_inverse": ("gradient", "full_inverse"),
    "sph": ("density", "sph"),
}
"""Passes of a Laplacian whose stencils are cached."""
_LAPLACIANS_WITHOUT_STENCIL = {"sum", "sph"}
"""Laplacians that use no cached stencil: cold, they make the same passes as cached; the
others add a "stencil" pass (for the weighting of the gradient they need)."""


# ---- clouds --------------------------------------------------------------------------------------
def lattice_cloud(size: int, dim: int, seed: int, dtype=np.float64) -> tuple[np.ndarray, float]:
    """The scattered lattice of about ``size`` points in [0, 1)^dim, randomly permuted.

    n = round(size^(1/dim)) points per axis, spacing Δ = 1/n, each point shifted by
    e_i c Δ / 2 (c = ``SCATTER``, e_i uniform in [-1, 1]^dim), then the rows shuffled.
    Returns the C-contiguous (n^dim, dim) array and Δ.
    """
    n = max(2, int(round(size ** (1.0 / dim))))
    delta = 1.0 / n
    rng = np.random.default_rng((seed, dim, n))
    axis = np.arange(n) * delta
    grid = np.stack(np.meshgrid(*([axis] * dim), indexing="ij"), axis=-1).reshape(-1, dim)
    points = grid + rng.uniform(-1.0, 1.0, grid.shape) * (SCATTER * delta / 2.0)
    return np.ascontiguousarray(points[rng.permutation(len(points))], dtype=dtype), delta


# ---- the two searches ----------------------------------------------------------------------------
def greenwater_neighbours(points: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """CSR lists (offsets, indices) of the C++ cell-grid search, self excluded."""
    suffix = f"{points.shape[1]}{'f' if points.dtype == np.float32 else 'd'}"
    return getattr(_core, f"find_neighbours{suffix}")(points, radius)


def scipy_neighbours(points: np.ndarray, radius: float, method: str, workers: int):
    """Every point's neighbours within ``radius`` from ``scipy.spatial.cKDTree`` (tree built here).

    ``"pairs"``: CSR lists (indptr, indices), self excluded, from ``query_pairs`` made symmetric.
    ``"ball_point"``: ``query_ball_point`` on ``workers`` threads, an object array of lists
    including the point itself.
    """
    tree = cKDTree(points)
    if method == "ball_point":
        return tree.query_ball_point(points, radius, return_sorted=False, workers=workers)
    if method != "pairs":
        raise ValueError(f"unknown scipy method {method!r}; choose one of: {', '.join(SCIPY_METHODS)}")
    pairs = tree.query_pairs(radius, output_type="ndarray")
    n = len(points)
    rows = np.concatenate((pairs[:, 0], pairs[:, 1]))
    cols = np.concatenate((pairs[:, 1], pairs[:, 0]))
    lists = csr_matrix((np.ones(rows.size, dtype=np.int8), (rows, cols)), shape=(n, n))
    return lists.indptr, lists.indices


def scipy_entries(result, method: str) -> int:
    """Neighbour-list entries of a ``scipy_neighbours`` result, self excluded."""
    if method == "ball_point":
        return int(sum(len(row) for row in result)) - len(result)
    return int(result[1].size)


# ---- timing and traffic --------------------------------------------------------------------------
def wall_time(fn) -> float:
    """Seconds of one call of ``fn``, the garbage collector paused; its result is freed after the clock stops."""
    gc.collect()
    gc.disable()
    try:
        start = time.perf_counter()
        result = fn()  # noqa: F841 (kept alive until the clock has stopped)
        return time.perf_counter() - start
    finally:
        gc.enable()


def interleaved_times(measures: dict, repeats: int, warm_up: bool = True) -> dict:
    """Seconds of each measurement over ``repeats`` rounds, each round taking one of every kind in
    turn, so that a slow phase of a noisy machine hits all of them alike.

    ``measures`` maps names to callables returning the seconds of one run; ``warm_up`` first
    runs an untimed round (caches filled, memory first touched).
    """
    if warm_up:
        for measure in measures.values():
            measure()
    times = {name: [] for name in measures}
    for _ in range(repeats):
        for name, measure in measures.items():
            times[name].append(measure())
    return times


def pass_bytes(name: str, n: int, entries: int, dim: int, real: int) -> int:
    """Compulsory bytes of one pass over the neighbour lists (TRAFFIC_MODEL)."""
    per_point = _PASS_REALS[name](dim) * real + (1 if name in _PASS_FLAGS else 0)
    return 4 * (n + 1) + 4 * entries + dim * real * n + per_point * n


def operation_passes(operation: str) -> tuple[str, ...]:
    """The passes of an operation of OPERATIONS: ``gradient``, ``laplacian_sum_cold``, ..."""
    if not operation.startswith("laplacian_"):
        return (operation,)
    variant, state = _laplacian_of(operation)
    passes = _LAPLACIAN_PASSES[variant]
    return ("stencil",) + passes if state == "cold" and variant not in _LAPLACIANS_WITHOUT_STENCIL else passes


def _laplacian_of(operation: str) -> tuple[str, str]:
    """("sum", "cold") of "laplacian_sum_cold"."""
    variant, state = operation[len("laplacian_"):].rsplit("_", 1)
    return variant, state


def figures(samples: list[float], n: int, traffic: int, stream: float) -> dict:
    """The median of ``samples`` and the throughput and bandwidth it gives."""
    t = statistics.median(samples)
    return {
        "median_s": t,
        "samples_s": samples,
        "points_per_s": n / t,
        "ns_per_point": t / n * 1e9,
        "bytes": traffic,
        "bandwidth_bytes_per_s": traffic / t,
        "stream_fraction": traffic / t / stream,
    }


# ---- one cloud -----------------------------------------------------------------------------------
def bench_search(layouts: dict, radius, repeats, method, workers, entries, stream) -> dict:
    """Our search and scipy's on every layout, runs interleaved, after a first run of each that
    checks scipy finds as many list entries as we do."""
    measures = {}
    for order, cloud in layouts.items():
        greenwater_neighbours(cloud, radius)
        found = scipy_entries(scipy_neighbours(cloud, radius, method, workers), method)
        if found != entries:
            raise RuntimeError(f"{order} order: scipy found {found} neighbour-list entries, greenwater {entries}")
        measures[order, "greenwater"] = partial(wall_time, partial(greenwater_neighbours, cloud, radius))
        measures[order, "scipy"] = partial(wall_time, partial(scipy_neighbours, cloud, radius, method, workers))
    times = interleaved_times(measures, repeats, warm_up=False)
    results = {}
    for order, cloud in layouts.items():
        n, dim = cloud.shape
        traffic = pass_bytes("search", n, entries, dim, cloud.itemsize)
        ours = figures(times[order, "greenwater"], n, traffic, stream)
        theirs = figures(times[order, "scipy"], n, traffic, stream)
        results[order] = {
            "greenwater": ours,
            "scipy": theirs,
            "scipy_over_greenwater": theirs["median_s"] / ours["median_s"],
        }
    return results


def operator_measure(operation: str, ops: gw.Operators, f: np.ndarray, u: np.ndarray):
    """A callable returning the seconds of one run of an operation of OPERATIONS."""
    if operation == "gradient":
        return partial(wall_time, partial(ops.gradient, f))
    if operation == "divergence":
        return partial(wall_time, partial(ops.divergence, u))
    variant, state = _laplacian_of(operation)
    if state == "cold":  # timed in C++, every stencil dropped first
        return partial(ops.time_laplacian, f, variant, repeats=1)
    return partial(wall_time, partial(ops.laplacian, f, variant))


def bench_operators(layouts: dict, radius, repeats, entries, stream) -> dict:
    """Every operation of OPERATIONS on every layout, runs interleaved across the layouts.

    Also counts the points whose B_i (default weighting) had to be regularised.
    """
    setups = {}
    for order, cloud in layouts.items():
        f = np.ascontiguousarray(np.sin(2.0 * np.pi * cloud).sum(axis=1))
        u = np.ascontiguousarray(np.cos(2.0 * np.pi * cloud))
        setups[order] = (gw.Operators(cloud, radius), f, u)
    results = {order: {"operators": {}} for order in layouts}
    for op in OPERATIONS:
        measures = {order: operator_measure(op, *setup) for order, setup in setups.items()}
        times = interleaved_times(measures, repeats, warm_up=op == "gradient")  # see OPERATIONS
        for order, cloud in layouts.items():
            n, dim = cloud.shape
            traffic = sum(pass_bytes(p, n, entries, dim, cloud.itemsize) for p in operation_passes(op))
            results[order]["operators"][op] = figures(times[order], n, traffic, stream)
    for order, (ops, _, _) in setups.items():
        results[order]["ill_conditioned_points"] = int(np.count_nonzero(ops.ill_conditioned()))
    return results


def bench_cloud(dim, dtype, size, h_over_spacing, args, workers, stream) -> dict:
    """One cloud, randomly permuted and Morton-sorted: search and operators."""
    points, delta = lattice_cloud(size, dim, args.seed, dtype)
    radius = h_over_spacing * delta
    n = len(points)
    sort_times = interleaved_times({"sort": partial(wall_time, partial(gw.morton_order, points, radius))}, args.repeats)
    layouts = {"random": points, "morton": np.ascontiguousarray(points[gw.morton_order(points, radius)])}
    entries = int(greenwater_neighbours(points, radius)[1].size)
    search = bench_search(layouts, radius, args.repeats, args.scipy_method, workers, entries, stream)
    operators = bench_operators(layouts, radius, args.repeats, entries, stream)
    return {
        "dim": dim,
        "dtype": np.dtype(dtype).name,
        "size_requested": size,
        "points": n,
        "points_per_axis": int(round(n ** (1.0 / dim))),
        "spacing": delta,
        "h_over_spacing": h_over_spacing,
        "radius": radius,
        "entries": entries,
        "neighbours_per_point": entries / n,
        "morton_order_s": statistics.median(sort_times["sort"]),
        "orders": {order: {"neighbour_search": search[order], **operators[order]} for order in layouts},
    }


# ---- report --------------------------------------------------------------------------------------
def machine_info() -> dict:
    """CPU model, core counts, memory, and the versions of Python, numpy, scipy and greenwater."""
    cpu, memory = platform.processor() or "unknown", None
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next((line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")), cpu)
        with open("/proc/meminfo") as fh:
            memory = next((int(line.split()[1]) * 1024 for line in fh if line.startswith("MemTotal:")), None)
    except OSError:
        pass
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {
        "cpu": cpu,
        "logical_cpus": os.cpu_count(),
        "usable_cpus": usable,
        "memory_bytes": memory,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "greenwater": gw.build_info(),
    }


_WIDTH = 32
"""Width of the operation column of the tables."""
_CELLS = 31
"""Width of the four figures of one ordering."""


def _label(operation: str) -> str:
    """"laplacian sum, cold" for "laplacian_sum_cold"; other operations keep their name."""
    return "laplacian {}, {}".format(*_laplacian_of(operation)) if operation.startswith("laplacian_") else operation


def _cells(fig: dict) -> str:
    """ns/point, Mpoints/s, GB/s and % of STREAM of one timing, _CELLS characters."""
    return (
        f"{fig['ns_per_point']:8.1f} {fig['points_per_s'] / 1e6:7.2f} "
        f"{fig['bandwidth_bytes_per_s'] / 1e9:6.2f} {100 * fig['stream_fraction']:6.1f}%"
    )


def _row(label: str, random: dict, morton: dict) -> str:
    """A table row: both orderings and the Morton order's gain in time."""
    gain = random["median_s"] / morton["median_s"]
    return f"{label:<{_WIDTH}}{_cells(random)}   {_cells(morton)}   {gain:6.2f}x"


def format_cloud(rec: dict) -> str:
    """The table of one cloud: a row per operation, random and Morton order side by side."""
    d, n = rec["dim"], rec["points"]
    head = (
        f"{d}D {rec['dtype']}, N = {n:,} ({rec['points_per_axis']}^{d}), h = {rec['h_over_spacing']:g} Δ, "
        f"{rec['neighbours_per_point']:.1f} neighbours/point (self excluded), "
        f"Morton sort {rec['morton_order_s'] * 1e3:.1f} ms"
    )
    columns = "   ns/pt   Mpt/s   GB/s  STREAM"
    lines = [
        head,
        f"{'':<{_WIDTH}}{'random order':^{_CELLS}}   {'Morton order':^{_CELLS}}   Morton",
        f"{'operation':<{_WIDTH}}{columns}   {columns}     gain",
    ]
    rnd, mor = rec["orders"]["random"], rec["orders"]["morton"]
    for who in ("greenwater", "scipy"):
        lines.append(_row(f"neighbour search, {who}", rnd["neighbour_search"][who], mor["neighbour_search"][who]))
    lines.append(
        f"{'  greenwater speed-up vs scipy':<{_WIDTH}}{rnd['neighbour_search']['scipy_over_greenwater']:7.2f}x"
        f"{'':<{_CELLS - 8 + 3}}{mor['neighbour_search']['scipy_over_greenwater']:7.2f}x"
    )
    for op in OPERATIONS:
        lines.append(_row(_label(op), rnd["operators"][op], mor["operators"][op]))
    flagged = rnd["ill_conditioned_points"]
    if flagged:
        lines.append(f"({flagged} points have an ill-conditioned B_i (wendland_c2), regularised)")
    return "\n".join(lines)


def format_summary(records: list[dict], method: str, threads: int) -> str:
    """Neighbour search medians against scipy for every cloud."""
    lines = [
        f"Neighbour search: greenwater vs scipy ({SCIPY_METHODS[method].format(threads=threads)}), medians",
        f"{'cloud':<26}{'order':<8}{'greenwater ms':>14}{'scipy ms':>11}{'speed-up':>10}",
    ]
    for rec in records:
        cloud = f"{rec['dim']}D {rec['dtype']} N={rec['points']:,}"
        for order in ORDERS:
            s = rec["orders"][order]["neighbour_search"]
            lines.append(
                f"{cloud:<26}{order:<8}{s['greenwater']['median_s'] * 1e3:14.1f}"
                f"{s['scipy']['median_s'] * 1e3:11.1f}{s['scipy_over_greenwater']:9.2f}x"
            )
    return "\n".join(lines)


def _size(text: str) -> int:
    """A --sizes value: a whole number of points, in any float notation (1e5)."""
    value = float(text)
    if not value >= 8 or value != int(value):
        raise argparse.ArgumentTypeError(f"a size must be a whole number of points >= 8 (got {text})")
    return int(value)


def parse_args(argv: list[str]) -> argparse.Namespace:
    """The options (see the module docstring), checked."""
    p = argparse.ArgumentParser(prog="greenwater bench operators", description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", type=_size, nargs="+", default=list(DEFAULT_SIZES),
                   help="requested points per cloud, e.g. 1e5 3e5 1e6 (default); rounded to a lattice")
    p.add_argument("--dims", type=int, nargs="+", choices=(2, 3), default=[2, 3], help="dimensions (default 2 3)")
    p.add_argument("--dtype", choices=("float64", "float32", "both"), default="float64",
                   help="precision (default float64)")
    p.add_argument("--repeats", type=int, default=5, help="runs per timing, median reported (default 5)")
    p.add_argument("--threads", type=int, default=None,
                   help="OpenMP threads, also scipy's workers for ball_point (default: greenwater's)")
    p.add_argument("--h2d", type=float, default=DEFAULT_H_OVER_SPACING[2], help="h / Δ in 2D (default 2.7)")
    p.add_argument("--h3d", type=float, default=DEFAULT_H_OVER_SPACING[3], help="h / Δ in 3D (default 2.0)")
    p.add_argument("--scipy-method", choices=tuple(SCIPY_METHODS), default="pairs",
                   help="scipy search compared with (default pairs: the fastest giving every list)")
    p.add_argument("--seed", type=int, default=0, help="seed of the clouds (default 0)")
    p.add_argument("--json", type=Path, default=Path("results/bench_operators.json"), help="where the figures go")
    args = p.parse_args(argv)
    if args.repeats < 1 or (args.threads is not None and args.threads < 1):
        p.error("--repeats and --threads must be at least 1")
    if not (args.h2d > 0 and args.h3d > 0):
        p.error("--h2d and --h3d must be positive")
    return args


def main(argv: list[str]) -> int:
    """Runs the benchmark, prints the tables and writes the JSON report; returns the exit status."""
    args = parse_args(argv)
    dtypes = {"float64": [np.float64], "float32": [np.float32], "both": [np.float64, np.float32]}[args.dtype]
    h_over_spacing = {2: args.h2d, 3: args.h3d}
    previous_threads = gw.num_threads()
    if args.threads is not None:
        gw.set_num_threads(args.threads)
    try:
        threads = gw.num_threads()
        machine = machine_info()
        stream = _core.stream_triad_bandwidth(STREAM_DOUBLES, STREAM_REPEATS)
        print(f"greenwater {gw.__version__} bench operators: {machine['cpu']}, {machine['usable_cpus']} usable CPUs")
        print(f"threads: {threads} (OpenMP); scipy: {SCIPY_METHODS[args.scipy_method].format(threads=threads)}")
        print(f"STREAM triad ({STREAM_DOUBLES} doubles an array, {threads} threads, median of {STREAM_REPEATS}): "
              f"{stream / 1e9:.2f} GB/s")
        print(f"medians of {args.repeats} runs; clouds: lattice scattered by c = {SCATTER:.0%}, "
              "randomly permuted vs Morton-sorted")
        print("cold = time_laplacian (stencils + gradient + Laplacian, timed in C++); cached = 2nd+ ops.laplacian")
        print(TRAFFIC_MODEL)
        records = []
        with warnings.catch_warnings():
            # Timing only: a few corner points may have regularised stencils (counted in the results).
            warnings.simplefilter("ignore", gw.GreenwaterWarning)
            for dtype in dtypes:
                for dim in args.dims:
                    for size in args.sizes:
                        rec = bench_cloud(dim, dtype, size, h_over_spacing[dim], args, threads, stream)
                        records.append(rec)
                        print()
                        print(format_cloud(rec), flush=True)
        print()
        print(format_summary(records, args.scipy_method, threads))
        report = {
            "benchmark": "operators",
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "machine": machine,
            "settings": {
                "sizes": args.sizes,
                "dims": args.dims,
                "dtypes": [np.dtype(t).name for t in dtypes],
                "repeats": args.repeats,
                "threads": threads,
                "scipy_workers": threads if args.scipy_method == "ball_point" else 1,
                "scipy_method": args.scipy_method,
                "scipy_method_description": SCIPY_METHODS[args.scipy_method].format(threads=threads),
                "h_over_spacing": {f"{d}d": h for d, h in h_over_spacing.items()},
                "scatter": SCATTER,
                "seed": args.seed,
                "kernel": "wendland_c2",
                "laplacian_kernels": {v: list(gw.default_kernels(v)) for v in gw.LAPLACIANS},
            },
            "stream_triad": {"array_doubles": STREAM_DOUBLES, "repeats": STREAM_REPEATS, "bytes_per_s": stream},
            "traffic_model": TRAFFIC_MODEL,
            "results": records,
        }
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2) + "\n")
        print(f"\nfigures written to {args.json}")
    finally:
        gw.set_num_threads(previous_threads)
    return 0
