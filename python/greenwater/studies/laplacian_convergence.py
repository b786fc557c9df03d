"""Convergence, accuracy and cost of the meshless Laplacians on Franke's function (thesis §5.1.1).

``greenwater study laplacians [--output DIR] [--quick] [--seeds N] [--repeats N] [--timing-threads N]``

Points fill the unit square (cube) on a lattice of spacing Δ (§5.1.1.1); scattered clouds
shift every point by ``e_i c Δ / 2`` with ``e_i`` uniform in [-1, 1]^d (§5.1.1.2). Every
Laplacian of ``greenwater.LAPLACIANS`` is applied to Franke's function (5.1) (its trivariate
extension in 3D, ``test_functions.FRANKE_3D``) with the thesis's weighting functions, and
compared with the exact Laplacian through the relative RMS error (5.2).

The error is taken over the *interior* points only, those whose distance to the boundary of
the unit square (cube) is at least the compact radius h: nearer the boundary the
neighbourhood is one-sided and no Laplacian is accurate (§5.1.1.4), which would swamp the
comparison of the operators. h is the compact radius (W = 0 for r >= h) as in the thesis.

Series (``h`` in units of Δ):

* 2D, Δ = 0.1 ... 0.003125 (six levels, §5.1.1.1): regular grids with h = 1.5, 2.5 (figure
  5.1); c = 30 % with h = 2.0, 2.7, 3.5 (figure 5.4), c = 60 % with h = 2.2, 2.7, 3.5
  (figure 5.5), c = 90 % with h = 2.7, 3.5 (figure 5.6).
* 3D, Δ = 1/10 ... 1/56 (six levels, ratio about sqrt 2): regular grids with h = 1.5, 2.5;
  c = 30 % and 60 % with the 2D values of h, kept for comparability although in 3D h = 2.0
  (c = 30 %) and h = 2.2, 2.7 (c = 60 %) fall short of r_min = sqrt(3) Δ (1 + c) (5.4).

Scattered errors are the mean over ``--seeds`` clouds (the thesis used at least 20); cloud
``s`` of a level is drawn from ``numpy.random.default_rng((s, d, n))`` (n points per axis),
so results are reproducible and every h and c of a level shift the points along the same e_i.

Observed convergence slopes are least-squares slopes of log(error) against log(Δ), reported
over three ranges: ``all`` levels, the three coarsest (``coarse``) and the three finest
(``fine``). On regular grids the fine slope is the asymptotic order (2 for the WLS
Laplacians). On scattered clouds at a fixed h/Δ the error of the WLS Laplacians levels off
at a floor that only a growing h/Δ lowers (§5.1.1.2): the coarse slope measures the
convergence before the levelling off, the fine slope falls towards 0 once the floor is
reached, and the SPH Laplacian's error grows (negative slopes).

The cost study times each Laplacian (``Operators.time_laplacian``: stencils and gradient
included, neighbour search excluded) on a 2D cloud with c = 60 % (Δ = 0.00625; 0.025 with
``--quick``), on one thread by default, and reports the time per point and the time
relative to the naive version at h = 2.0 Δ, the analogue of table 5.1.

Output in ``--output`` (default ``results/laplacians``): ``convergence_{2d,3d}_cXX.png``
(error against Δ, one panel per h, like figures 5.1 and 5.4-5.6), ``cost_2d_c60.png``
(error against time per point) and ``summary.json`` (every error, slope and cost).
``--quick`` runs a coarse 2D subset in a few seconds for the test suite.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

import greenwater as gw
from greenwater.studies.test_functions import franke

VARIANTS: tuple[str, ...] = gw.LAPLACIANS
LABELS = {
    "naive": "naive (3.30)",
    "sum": "sum (3.36)",
    "basic_inverse": "basic inverse (3.44)",
    "full_inverse": "full inverse (3.40)",
    "sph": "SPH (Brookshaw)",
}
SLOPE_LEVELS = 3
"""Number of levels in the ``coarse`` and ``fine`` slope fits."""
DELTAS_2D = (0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125)
DELTAS_3D = (1 / 10, 1 / 14, 1 / 20, 1 / 28, 1 / 40, 1 / 56)
QUICK_DELTAS_2D = (0.1, 0.05, 0.025, 0.0125)
FACTORS = {0.0: (1.5, 2.5), 0.3: (2.0, 2.7, 3.5), 0.6: (2.2, 2.7, 3.5), 0.9: (2.7, 3.5)}
"""h/Δ per scatter c: figures 5.1 (regular) and 5.4-5.6."""
TIMING_ROUNDS = 3
"""Rounds of timings in the cost study; the least median counts."""
COST_FACTORS = (2.0, 2.2, 2.7, 3.5)
"""h/Δ of the cost study: those of table 5.1 and of figure 5.5 (c = 60 %)."""


@dataclass(frozen=True)
class SeriesSpec:
    """A convergence series: dimension, scatter c (fraction), h/Δ and the levels Δ."""

    dim: int
    scatter: float
    factor: float
    deltas: tuple[float, ...]


@dataclass
class SeriesResult:
    """Errors (5.2) of every variant per level (mean and standard deviation over the seeds).

    ``interior_points`` counts the measured points of cloud 0 of each level.
    """

    dim: int
    scatter: float
    factor: float
    deltas: list[float]
    seeds: int
    points: list[int]
    interior_points: list[int]
    errors: dict[str, list[float]]
    error_std: dict[str, list[float]]
    slopes: dict[str, dict[str, float]]


def series_specs(quick: bool) -> list[SeriesSpec]:
    """The convergence series of the full study or of ``--quick``.

    The quick subset is 2D, c = 0 and 60 %, on the four coarsest levels: the scattered
    errors converge between Δ = 0.1 and 0.025 and level off after, while on regular grids
    Δ = 0.1 is still pre-asymptotic for h = 2.5 Δ, so the order is read on 0.05 ... 0.0125.
    """
    if quick:
        grid = [(2, c, QUICK_DELTAS_2D) for c in (0.0, 0.6)]
    else:
        grid = [(2, c, DELTAS_2D) for c in (0.0, 0.3, 0.6, 0.9)] + [(3, c, DELTAS_3D) for c in (0.0, 0.3, 0.6)]
    return [SeriesSpec(d, c, h, deltas) for d, c, deltas in grid for h in FACTORS[c]]


# ---- point clouds and errors ---------------------------------------------------------------------
def lattice(dim: int, delta: float) -> np.ndarray:
    """Nodes of the lattice of spacing Δ on [0, 1]^dim, shape (n^dim, dim); 1/Δ must be an integer."""
    cells = int(round(1.0 / delta))
    if cells < 1 or abs(cells * delta - 1.0) > 1e-9:
        raise ValueError(f"1/delta must be a positive integer (got delta = {delta})")
    axis = np.linspace(0.0, 1.0, cells + 1)
    return np.stack(np.meshgrid(*([axis] * dim), indexing="ij"), axis=-1).reshape(-1, dim)


def scattered_cloud(dim: int, delta: float, scatter: float, seed: int) -> np.ndarray:
    """The lattice with every point shifted by e_i c Δ / 2, e_i uniform in [-1, 1]^dim (§5.1.1.2).

    ``scatter`` is c as a fraction (0.6 for 60 %); c = 0 gives the lattice itself.
    """
    points = lattice(dim, delta)
    if scatter == 0.0:
        return points
    n = int(round(1.0 / delta)) + 1
    e = np.random.default_rng((seed, dim, n)).uniform(-1.0, 1.0, points.shape)
    return points + e * (scatter * delta / 2.0)


def interior(points: np.ndarray, radius: float) -> np.ndarray:
    """Mask of the points at distance at least ``radius`` from the boundary of [0, 1]^d."""
    return np.all((points >= radius) & (points <= 1.0 - radius), axis=1)


def relative_error(approx: np.ndarray, exact: np.ndarray) -> float:
    """Relative RMS error (5.2): ||approx - exact||_2 / ||exact||_2."""
    return float(np.linalg.norm(approx - exact) / np.linalg.norm(exact))


def laplacian_errors(points: np.ndarray, radius: float) -> dict[str, float]:
    """Error (5.2) of each variant on Franke's function over the interior points of the cloud."""
    test = franke(points.shape[1])
    f = test(points)
    mask = interior(points, radius)
    exact = test.laplacian(points[mask])
    ops = gw.Operators(points, radius)
    with warnings.catch_warnings():
        # Degenerate stencils are flagged at the corners; they lie outside the measured interior.
        warnings.simplefilter("ignore", gw.GreenwaterWarning)
        return {v: relative_error(ops.laplacian(f, v)[mask], exact) for v in VARIANTS}


def fitted_slope(deltas, errors) -> float:
    """Least-squares slope of log(error) against log(Δ)."""
    return float(np.polyfit(np.log(deltas), np.log(errors), 1)[0])


def observed_slopes(deltas, errors) -> dict[str, float]:
    """Slopes over ``all`` levels and over the ``SLOPE_LEVELS`` coarsest and finest (Δ in decreasing order)."""
    return {
        "all": fitted_slope(deltas, errors),
        "coarse": fitted_slope(deltas[:SLOPE_LEVELS], errors[:SLOPE_LEVELS]),
        "fine": fitted_slope(deltas[-SLOPE_LEVELS:], errors[-SLOPE_LEVELS:]),
    }


def run_series(spec: SeriesSpec, seeds: int) -> SeriesResult:
    """Errors of every variant on every level of a series, averaged over ``seeds`` clouds.

    A regular grid (c = 0) has a single cloud per level whatever ``seeds`` is.
    """
    n_clouds = 1 if spec.scatter == 0.0 else seeds
    points, inside = [], []
    errors = {v: [] for v in VARIANTS}
    error_std = {v: [] for v in VARIANTS}
    for delta in spec.deltas:
        radius = spec.factor * delta
        clouds = [scattered_cloud(spec.dim, delta, spec.scatter, seed) for seed in range(n_clouds)]
        per_seed = [laplacian_errors(cloud, radius) for cloud in clouds]
        points.append(int(clouds[0].shape[0]))
        inside.append(int(np.count_nonzero(interior(clouds[0], radius))))
        for v in VARIANTS:
            values = [e[v] for e in per_seed]
            errors[v].append(float(np.mean(values)))
            error_std[v].append(float(np.std(values)))
    deltas = list(spec.deltas)
    slopes = {v: observed_slopes(deltas, errors[v]) for v in VARIANTS}
    return SeriesResult(
        spec.dim, spec.scatter, spec.factor, deltas, n_clouds, points, inside, errors, error_std, slopes
    )


# ---- cost ------------------------------------------------------------------------------------------
@dataclass
class CostRow:
    """Time per point, time relative to the reference, and mean error (5.2) of one (variant, h)."""

    variant: str
    factor: float
    ns_per_point: float
    relative_cost: float
    error: float


@dataclass
class CostResult:
    """Time per point and error of every (variant, h) on one resolution (table 5.1)."""

    dim: int
    scatter: float
    delta: float
    points: int
    seeds: int
    repeats: int
    threads: int
    rows: list[CostRow]


def run_cost(dim: int, delta: float, scatter: float, factors, seeds: int, repeats: int, threads: int = 1) -> CostResult:
    """Time per point on cloud 0 and mean error over ``seeds`` clouds, per variant and h.

    The time is the least of ``TIMING_ROUNDS`` medians of ``repeats`` runs of
    ``time_laplacian``, each round going through every (variant, h) so that a passing load
    on the machine cannot bias one of them. The timings run on ``threads`` OpenMP threads
    (by default one: CPU time per point as in table 5.1); the thread count is restored
    afterwards. ``relative_cost`` is normalised to the naive version at the first h of
    ``factors``.
    """
    clouds = [scattered_cloud(dim, delta, scatter, s) for s in range(seeds)]
    n = clouds[0].shape[0]
    f = franke(dim)(clouds[0])
    errors = {h: [laplacian_errors(cloud, h * delta) for cloud in clouds] for h in factors}
    operators = {h: gw.Operators(clouds[0], h * delta) for h in factors}
    seconds = {(v, h): np.inf for h in factors for v in VARIANTS}
    previous_threads = gw.num_threads()
    gw.set_num_threads(threads)
    try:
        for _ in range(TIMING_ROUNDS):
            for v, h in seconds:
                seconds[v, h] = min(seconds[v, h], operators[h].time_laplacian(f, v, repeats=repeats))
    finally:
        gw.set_num_threads(previous_threads)
    reference = seconds["naive", factors[0]]
    rows = [
        CostRow(v, h, t / n * 1e9, t / reference, float(np.mean([e[v] for e in errors[h]])))
        for (v, h), t in seconds.items()
    ]
    return CostResult(dim, scatter, delta, int(n), seeds, repeats, threads, rows)


# ---- charts ----------------------------------------------------------------------------------------
def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _series_title(dim: int, scatter: float) -> str:
    arrangement = "regular grid" if scatter == 0.0 else f"scattered, c = {scatter:.0%}"
    return f"Franke's function, {dim}D, {arrangement}"


def plot_convergence(results: list[SeriesResult], path: Path) -> None:
    """Error (5.2) against Δ, log-log, one panel per h and one line per variant, with reference slopes."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(results), figsize=(4.6 * len(results), 4.2), squeeze=False, sharey=True)
    for ax, res in zip(axes[0], results):
        deltas = np.asarray(res.deltas)
        for v in VARIANTS:
            ax.loglog(deltas, res.errors[v], marker="o", ms=4, label=LABELS[v])
        # Reference slopes through half the naive error at the middle level, beside the data.
        mid = len(deltas) // 2
        for order in (2,) if res.scatter == 0.0 else (1, 2):
            ref = 0.5 * res.errors["naive"][mid] * (deltas / deltas[mid]) ** order
            ax.loglog(deltas, ref, color="0.4", ls={1: ":", 2: "--"}[order], lw=1, label=f"slope {order}")
        ax.set_title(f"h = {res.factor:g}Δ")
        ax.set_xlabel("Δ")
        ax.grid(True, which="both", lw=0.3)
    axes[0][0].set_ylabel("relative error (5.2)")
    axes[0][-1].legend(fontsize=8)
    fig.suptitle(_series_title(results[0].dim, results[0].scatter))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_cost(cost: CostResult, path: Path) -> None:
    """Error against time per point, one marker per (variant, h): speed versus accuracy (table 5.1)."""
    plt = _pyplot()
    markers = dict(zip(sorted({r.factor for r in cost.rows}), "osD^v"))
    colours = {v: f"C{k}" for k, v in enumerate(VARIANTS)}
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for r in cost.rows:
        ax.loglog(r.ns_per_point, r.error, ls="none", marker=markers[r.factor], color=colours[r.variant], ms=7)
    for v in VARIANTS:
        ax.plot([], [], ls="none", marker="s", color=colours[v], label=LABELS[v])
    for factor, m in markers.items():
        ax.plot([], [], ls="none", marker=m, color="0.3", label=f"h = {factor:g}Δ")
    ax.set_xlabel(f"time per point (ns, {cost.threads} OpenMP thread(s))")
    ax.set_ylabel("relative error (5.2)")
    ax.set_title(f"{_series_title(cost.dim, cost.scatter)}, Δ = {cost.delta:g}, N = {cost.points}")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ---- tables ----------------------------------------------------------------------------------------
def format_series(res: SeriesResult) -> str:
    """Errors per level and the three slopes of every variant, as a text table."""
    head = f"{_series_title(res.dim, res.scatter)}, h = {res.factor:g}Δ ({res.seeds} cloud(s) per level)"
    cols = "".join(f"{d:>10.4g}" for d in res.deltas)
    lines = [head, f"  {'variant':<14}{cols}   slope: all coarse  fine"]
    for v in VARIANTS:
        s = res.slopes[v]
        errs = "".join(f"{e:>10.2e}" for e in res.errors[v])
        lines.append(f"  {v:<14}{errs}   {s['all']:>10.2f}{s['coarse']:>7.2f}{s['fine']:>6.2f}")
    return "\n".join(lines)


def format_cost(cost: CostResult) -> str:
    """Relative cost (normalised to naive at the first h, like table 5.1), time per point and error."""
    factors = sorted({r.factor for r in cost.rows})
    by = {(r.variant, r.factor): r for r in cost.rows}
    head = "".join(f"{v:>15}" for v in VARIANTS)
    lines = [
        f"Cost: {_series_title(cost.dim, cost.scatter)}, Δ = {cost.delta:g}, N = {cost.points}, "
        f"{cost.threads} OpenMP thread(s), least of {TIMING_ROUNDS} medians of {cost.repeats}",
        f"  relative cost (naive at h = {factors[0]:g}Δ = 1)",
        f"  {'h':<7}{head}",
    ]
    for factor in factors:
        lines.append(f"  {factor:<5g}Δ " + "".join(f"{by[v, factor].relative_cost:>15.2f}" for v in VARIANTS))
    lines += ["  time per point (ns) / error (5.2)", f"  {'h':<7}{head}"]
    for factor in factors:
        cells = "".join(f"{by[v, factor].ns_per_point:>6.0f} /{by[v, factor].error:>7.1e}" for v in VARIANTS)
        lines.append(f"  {factor:<5g}Δ " + cells)
    return "\n".join(lines)


# ---- driver ----------------------------------------------------------------------------------------
def run_study(output: Path, quick: bool, seeds: int, repeats: int, timing_threads: int = 1) -> dict:
    """Runs every series and the cost study, writes the charts and ``summary.json``, prints the tables."""
    output.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    series = []
    for spec in series_specs(quick):
        res = run_series(spec, seeds)
        print(format_series(res), flush=True)
        series.append(res)
    charts = []
    for key in sorted({(r.dim, r.scatter) for r in series}):
        path = output / f"convergence_{key[0]}d_c{round(key[1] * 100):02d}.png"
        plot_convergence([r for r in series if (r.dim, r.scatter) == key], path)
        charts.append(path.name)
    cost = run_cost(2, 0.025 if quick else 0.00625, 0.6, COST_FACTORS, seeds, repeats, timing_threads)
    print(format_cost(cost), flush=True)
    cost_path = output / "cost_2d_c60.png"
    plot_cost(cost, cost_path)
    charts.append(cost_path.name)
    summary = {
        "study": "thesis §5.1.1: meshless Laplacians on Franke's function",
        "error": "relative RMS (5.2) over the points at distance >= h from the boundary",
        "slopes": (
            "least-squares slope of log(error) vs log(delta): "
            f"all levels, {SLOPE_LEVELS} coarsest, {SLOPE_LEVELS} finest"
        ),
        "quick": quick,
        "seeds": seeds,
        "kernels": {v: dict(zip(("laplacian", "gradient"), gw.default_kernels(v))) for v in VARIANTS},
        "build": gw.build_info(),
        "series": [asdict(r) for r in series],
        "cost": asdict(cost),
        "charts": charts,
        "wall_seconds": time.perf_counter() - start,
    }
    (output / "summary.json").write_text(json.dumps(summary, indent=1))
    print(f"wrote {len(charts)} charts and summary.json to {output} in {summary['wall_seconds']:.0f} s")
    return summary


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="greenwater study laplacians", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--output", type=Path, default=Path("results/laplacians"), help="directory for charts and summary.json"
    )
    p.add_argument("--quick", action="store_true", help="coarse 2D subset (c = 0 and 60 %%, four levels, one seed)")
    p.add_argument("--seeds", type=int, default=None, help="scattered clouds per level (default 5, 1 with --quick)")
    p.add_argument("--repeats", type=int, default=7, help="timings per Laplacian in the cost study (median)")
    p.add_argument("--timing-threads", type=int, default=1, help="OpenMP threads of the cost study's timings")
    args = p.parse_args(argv)
    seeds = args.seeds if args.seeds is not None else (1 if args.quick else 5)
    if min(seeds, args.repeats, args.timing_threads) < 1:
        p.error("--seeds, --repeats and --timing-threads must be at least 1")
    run_study(args.output, args.quick, seeds, args.repeats, args.timing_threads)
    return 0
