"""Boundary value problems solved in strong form on scattered point clouds (thesis §5.1.2).

``greenwater study bvp [--output DIR] [--quick] [--seed N] [--repeats N]``

Four problems, each on clouds from ``greenwater.clouds.fill`` (a lattice of spacing Δ whose
points are shifted by up to c Δ / 2 per coordinate, the points nearest the boundary projected
onto it and tagged), solved with every Laplacian of ``greenwater.LAPLACIANS``:

* §5.1.2.1 (figure 5.8) ``square``: ∇²u = f on the unit square, Dirichlet, u = Franke's
  function (5.1), f its exact Laplacian. c = 30 / 60 / 90 % with h = 2.0 / 2.7 / 3.5 Δ,
  Δ = 0.1 ... 0.00625.
* §5.1.2.2 (figure 5.10) ``star``: ∇·(β∇u) = f inside r(θ) = 0.5 + 0.2 sin 5θ, Dirichlet,
  β = 2 + sin(xy), u = e^x (x² sin y + y²); f = β ∇²u + ∇β·∇u analytically, with the exact
  ∇β passed to the solver. Same c / h pairs, Δ = 0.1 ... 0.00625.
* §5.1.2.3 (figure 5.12) ``flower``: du/dt = ∇²u + g inside φ = 0.4 cos 8θ + |x| − π < 0
  (in [−1.5π, 1.5π]²), Robin du/dn + α u = f_R with α = 1 on the whole boundary,
  u = −e^{−2t} cos x cos y. Here u_t = 2 e^{−2t} cos x cos y = ∇²u, so g = u_t − ∇²u = 0
  (``flower_source`` evaluates both terms, the tests check them by finite differences).
  Implicit Euler from t = 0 to 1: each step solves ∇²u − u/Δt = −u_old/Δt − g with
  ``reaction = 1/Δt`` and the Robin value ∂u/∂n + α u from the exact gradient and the
  cloud's outward normals, warm-started from the previous step. h = 2.7 Δ, c = 30 / 60 /
  90 %, Δ = 0.4 ... 0.05.
* §5.1.2.4 (figure 5.13) ``sphere``: ∇·(β∇u) = f in |x − (½,½,½)| < 0.3, Dirichlet, β = xyz
  (0.2 ... 0.8 per coordinate inside, so β > 0), u = sin 4πx sin 4πy sin 4πz, h = 2.7 Δ,
  c = 30 / 60 / 90 %, Δ = 0.05 ... 0.01.

The error is the relative RMS error (5.8) over every point of the cloud, boundary points
included (the thesis's (5.8) sums over all points; on Dirichlet points it is zero).

Robin rows. The Robin rows use the one-sided difference (3.17) to the parent point
(``neumann="finite_difference"``). The library's default Taylor form (3.19) / (3.59) takes
the Laplacian at the parent as ``f_p / β_p``, the interior right-hand side; with a reaction
term the interior right-hand side is ``−u_old/Δt``, not ∇²u, so the correction becomes
``d²/2 · (−u_old/Δt)`` and the implicit-Euler solution blows up as Δt shrinks (reported in
``summary.json`` under ``notes``). The thesis's remark that the Robin gradient is (3.10) is
the linear extrapolation (3.18): it is run as a side series (sum Laplacian, c = 60 %), with
a second side series without the positive-stencil clamp of §3.6.2.

Time step. Implicit Euler is first order in Δt; for this solution its relative error at
t = 1 is about 1.6 Δt (measured). Each flower run is made with Δt and Δt/2 (Δt = 0.005 in
the full study): the reported error is that of the Δt/2 run, ``time_errors`` is
‖u_{Δt/2} − u_{Δt}‖ / ‖u‖, the estimate of its time error (the error is proportional to
Δt), and ``richardson_errors`` is the error of 2 u_{Δt/2} − u_{Δt}, the spatial error with
the first-order time error removed. The fixed Δt keeps the time error (≈ 0.4 %) below the
spatial error of every variant at every level; the spatial errors converge at about first
order, so a Δt ∝ Δ² rule would only add steps.

Linear systems. Every solve is QMRCGStab (the thesis's choice, §5.1.2.5) with the Jacobi
preconditioner to a relative residual of 1e-10, so the algebraic error is negligible, with
the library's default operators (the sum version from its stored coefficients, the other
variants assembled at set-up). A solve that does not converge is repeated with GMRES and,
in 2D, by a direct sparse solve; ``solvers`` records what was used.

Solver study (figure 5.14): the square problem with Δ = 0.025, c = 60 %, h = 2.7 Δ, every
Krylov method × every variant, relative error (5.8) per iteration (``exact=``), and the
error against wall time: the final error against the Krylov solve's ``seconds`` (least of
``--repeats`` runs without ``exact=``, whose per-iteration error costs time), and the error
against the cumulative time after k iterations, taken as t_0 + (t − t_0) k / iterations with
t_0 the time of a zero-iteration solve (set-up and initial residual; for ``matrix_free=False``
this includes the assembly of the CSR matrix, which the solver redoes on every call). The
sum Laplacian appears three times: with stored coefficients (the default), fully matrix-free
(``storage="matrix_free"``) and as a CSR matrix assembled by the solve
(``solve(matrix_free=False)``). CG is included: the
rows are normalised to a diagonal of −1 (§3.6.2), the matrix is neither symmetric nor
positive definite, and CG stops at iteration 0 with a breakdown (p^T A p <= 0).

All computations run on one OpenMP thread (restored afterwards) so that the timings are
stable on a shared machine.

Orders: least-squares slope of log(error) against log(Δ) over all levels (``all``) and the
three coarsest / finest (``coarse`` / ``fine``), as in ``greenwater study laplacians``.

Output in ``--output`` (default ``results/bvp``): ``bvp_{square,star,flower,sphere}.png``
(error against Δ, one panel per c), ``solver_iterations.png`` (error per iteration, one
panel per Krylov method), ``solver_time.png`` (error against cumulative time),
``solver_tradeoff.png`` (final error against solve time) and ``summary.json``.
``--quick``: c = 60 % only, the sum and naive Laplacians, three coarse levels per problem.
"""

from __future__ import annotations

import argparse
import json
import re
import time
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import scipy.sparse.linalg as spla

import greenwater as gw
from greenwater.studies.laplacian_convergence import SLOPE_LEVELS, fitted_slope
from greenwater.studies.test_functions import FRANKE_2D

VARIANTS: tuple[str, ...] = gw.LAPLACIANS
QUICK_VARIANTS: tuple[str, ...] = ("sum", "naive")
METHODS: tuple[str, ...] = gw.SOLVERS
LABELS = {
    "naive": "naive (3.30)",
    "sum": "sum (3.36)",
    "basic_inverse": "basic inverse (3.44)",
    "full_inverse": "full inverse (3.40)",
    "sph": "SPH (Brookshaw)",
}
PROBLEMS: tuple[str, ...] = ("square", "star", "flower", "sphere")
TITLES = {
    "square": "§5.1.2.1 unit square, Dirichlet, Franke (fig. 5.8)",
    "star": "§5.1.2.2 star, ∇·(β∇u) = f, Dirichlet (fig. 5.10)",
    "flower": "§5.1.2.3 flower, diffusion, Robin α = 1, t = 1 (fig. 5.12)",
    "sphere": "§5.1.2.4 sphere, 3D ∇·(β∇u) = f, Dirichlet (fig. 5.13)",
}
PAIRS = ((0.3, 2.0), (0.6, 2.7), (0.9, 3.5))
"""(c, h/Δ) of figures 5.8 and 5.10."""
CONSTANT_H = 2.7
"""h/Δ of figures 5.12 and 5.13, for c = 30, 60 and 90 %."""
SCATTERS = (0.3, 0.6, 0.9)
DELTAS = {
    "square": (0.1, 0.05, 0.025, 0.0125, 0.00625),
    "star": (0.1, 0.05, 0.025, 0.0125, 0.00625),
    "flower": (0.4, 0.2, 0.1, 0.05),
    "sphere": (0.05, 0.04, 0.03, 0.02, 0.015, 0.01),
}
QUICK_DELTAS = {
    "square": (0.1, 0.05, 0.025),
    "star": (0.05, 0.025, 0.0125),
    "flower": (0.4, 0.2, 0.1),
    "sphere": (0.05, 0.04, 0.03),
}
TIME_STEP = 0.005
"""Δt of the coarser of the two implicit-Euler runs of the flower problem (full study)."""
QUICK_TIME_STEP = 0.04
ALPHA = 1.0
"""Robin coefficient of §5.1.2.3."""
ROBIN_FORM = "finite_difference"
"""The Robin / Neumann row: the one-sided difference (3.17) (see the module docstring)."""
TOL = 1e-10
MAX_ITERATIONS = 5000
DIRECT_LIMIT = 200_000
"""Largest 2D system solved directly when the Krylov solvers fail."""
SOLVER_STUDY = {"delta": 0.025, "scatter": 0.6, "factor": 2.7, "tol": 1e-10, "max_iterations": 1000}
ROBIN = gw.poisson.KINDS["robin"]


# ---- exact solutions ---------------------------------------------------------------------------------
def _xy(p):
    p = np.asarray(p, dtype=float)
    return p[:, 0], p[:, 1]


# §5.1.2.2: beta = 2 + sin(xy), u = e^x (x^2 sin y + y^2)
def star_beta(p) -> np.ndarray:
    x, y = _xy(p)
    return 2.0 + np.sin(x * y)


def star_beta_gradient(p) -> np.ndarray:
    x, y = _xy(p)
    c = np.cos(x * y)
    return np.stack([y * c, x * c], axis=1)


def star_u(p) -> np.ndarray:
    x, y = _xy(p)
    return np.exp(x) * (x**2 * np.sin(y) + y**2)


def star_gradient(p) -> np.ndarray:
    """(u_x, u_y) = e^x (x² sin y + 2x sin y + y², x² cos y + 2y)."""
    x, y = _xy(p)
    e = np.exp(x)
    return np.stack([e * (x**2 * np.sin(y) + 2 * x * np.sin(y) + y**2), e * (x**2 * np.cos(y) + 2 * y)], axis=1)


def star_laplacian(p) -> np.ndarray:
    """u_xx + u_yy = e^x (x² sin y + 4x sin y + 2 sin y + y²) + e^x (2 − x² sin y)."""
    x, y = _xy(p)
    return np.exp(x) * (4 * x * np.sin(y) + 2 * np.sin(y) + y**2 + 2)


def star_f(p) -> np.ndarray:
    """∇·(β∇u) = β ∇²u + ∇β·∇u."""
    return star_beta(p) * star_laplacian(p) + np.sum(star_beta_gradient(p) * star_gradient(p), axis=1)


# §5.1.2.3: u = -e^{-2t} cos x cos y, du/dt = lap u + g, Robin du/dn + alpha u
def flower_u(p, t: float) -> np.ndarray:
    x, y = _xy(p)
    return -np.exp(-2.0 * t) * np.cos(x) * np.cos(y)


def flower_gradient(p, t: float) -> np.ndarray:
    x, y = _xy(p)
    e = np.exp(-2.0 * t)
    return np.stack([e * np.sin(x) * np.cos(y), e * np.cos(x) * np.sin(y)], axis=1)


def flower_dudt(p, t: float) -> np.ndarray:
    x, y = _xy(p)
    return 2.0 * np.exp(-2.0 * t) * np.cos(x) * np.cos(y)


def flower_laplacian(p, t: float) -> np.ndarray:
    """u_xx = u_yy = e^{−2t} cos x cos y."""
    x, y = _xy(p)
    return 2.0 * np.exp(-2.0 * t) * np.cos(x) * np.cos(y)


def flower_source(p, t: float) -> np.ndarray:
    """g = du/dt − ∇²u, identically zero for this solution."""
    return flower_dudt(p, t) - flower_laplacian(p, t)


def flower_robin(p, normal, t: float, alpha: float = ALPHA) -> np.ndarray:
    """The Robin value ∂u/∂n + α u with the outward normals ``normal``."""
    return np.sum(flower_gradient(p, t) * np.asarray(normal), axis=1) + alpha * flower_u(p, t)


# §5.1.2.4: beta = xyz, u = sin(4 pi x) sin(4 pi y) sin(4 pi z)
WAVE = 4.0 * np.pi


def sphere_beta(p) -> np.ndarray:
    return np.prod(np.asarray(p, dtype=float), axis=1)


def sphere_beta_gradient(p) -> np.ndarray:
    x, y, z = np.asarray(p, dtype=float).T
    return np.stack([y * z, x * z, x * y], axis=1)


def sphere_u(p) -> np.ndarray:
    return np.prod(np.sin(WAVE * np.asarray(p, dtype=float)), axis=1)


def sphere_gradient(p) -> np.ndarray:
    s, c = np.sin(WAVE * np.asarray(p, dtype=float)), np.cos(WAVE * np.asarray(p, dtype=float))
    return WAVE * np.stack([c[:, 0] * s[:, 1] * s[:, 2], s[:, 0] * c[:, 1] * s[:, 2], s[:, 0] * s[:, 1] * c[:, 2]], axis=1)


def sphere_f(p) -> np.ndarray:
    """∇·(β∇u) = β ∇²u + ∇β·∇u with ∇²u = −3 (4π)² u."""
    return sphere_beta(p) * (-3.0 * WAVE**2) * sphere_u(p) + np.sum(sphere_beta_gradient(p) * sphere_gradient(p), axis=1)


def region(problem: str) -> gw.clouds.Region:
    """The domain of a problem."""
    if problem == "square":
        return gw.clouds.unit_box(2)
    if problem == "star":
        return gw.clouds.ParametricCurve(gw.clouds.star)
    if problem == "flower":
        b = 1.5 * np.pi
        return gw.clouds.LevelSet(gw.clouds.flower_phi, ([-b, -b], [b, b]))
    if problem == "sphere":
        return gw.clouds.Ball([0.5, 0.5, 0.5], 0.3)
    raise ValueError(f"unknown problem {problem!r}; choose one of: {', '.join(PROBLEMS)}")


def make_cloud(problem: str, delta: float, scatter: float, seed: int) -> gw.clouds.BoundaryCloud:
    return gw.clouds.fill(
        region(problem), delta, scatter=scatter, seed=seed, conditions="robin" if problem == "flower" else "dirichlet"
    )


def steady_data(problem: str, cloud) -> dict:
    """Right-hand side (f inside, g on the Dirichlet points), exact solution and coefficients."""
    x = cloud.points
    if problem == "square":
        exact, f, coefficients = FRANKE_2D(x), FRANKE_2D.laplacian(x), {}
    elif problem == "star":
        exact, f = star_u(x), star_f(x)
        coefficients = {"beta": star_beta(x), "beta_gradient": star_beta_gradient(x)}
    elif problem == "sphere":
        exact, f = sphere_u(x), sphere_f(x)
        coefficients = {"beta": sphere_beta(x), "beta_gradient": sphere_beta_gradient(x)}
    else:
        raise ValueError(f"{problem!r} is not a steady Dirichlet problem")
    return {"rhs": np.where(cloud.interior, f, exact), "exact": exact, "coefficients": coefficients}


def relative_error(u, exact) -> float:
    """Relative error (5.8)."""
    return float(np.linalg.norm(u - exact) / np.linalg.norm(exact))


# ---- solving -----------------------------------------------------------------------------------------
@dataclass
class SolveInfo:
    solver: str
    iterations: int
    seconds: float


def solve(problem: gw.PoissonProblem, rhs, x0=None) -> tuple[np.ndarray, SolveInfo]:
    """QMRCGStab to ``TOL``; GMRES, then (2D) a direct solve if it fails. ``iterations`` counts
    the Krylov iterations of every attempt."""
    total, iterations = 0.0, 0
    for method in ("qmrcgstab", "gmres"):
        sol = problem.solve(rhs, solver=method, tol=TOL, max_iterations=MAX_ITERATIONS, x0=x0, raise_on_failure=False)
        total += sol.seconds
        iterations += sol.iterations
        if sol.converged:
            return sol.u, SolveInfo(method, iterations, total)
    if problem.operators.dim == 2 and problem.size <= DIRECT_LIMIT:
        start = time.perf_counter()
        u = spla.spsolve(problem.matrix().tocsc(), problem.rhs_vector(rhs))
        return u, SolveInfo("direct", iterations, total + time.perf_counter() - start)
    return sol.u, SolveInfo(f"{method} (not converged: {sol.status})", iterations, total)


def build_problem(cloud, radius: float, laplacian: str, options: dict, **kwargs):
    """A PoissonProblem and the number of interior rows with degenerate stencils that its
    GreenwaterWarning reports (other GreenwaterWarnings, e.g. a singular system, are raised again)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", gw.GreenwaterWarning)
        problem = gw.PoissonProblem(cloud.points, radius, laplacian=laplacian, **options, **kwargs)
    degenerate = 0
    for w in caught:
        match = re.match(r"(\d+) interior rows had degenerate stencils", str(w.message))
        if match and issubclass(w.category, gw.GreenwaterWarning):
            degenerate += int(match.group(1))
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return problem, degenerate


def diffusion(cloud, radius: float, laplacian: str, options: dict, dt: float) -> tuple[np.ndarray, dict]:
    """Implicit Euler for §5.1.2.3 from t = 0 to 1 with step ``dt``; returns u(1) and statistics."""
    x, normal = cloud.points, cloud.normal
    robin = cloud.kind == ROBIN
    boundary = gw.Boundary(cloud.kind, normal, cloud.parent, np.where(robin, ALPHA, 0.0))
    options = {"neumann": ROBIN_FORM, **options}
    problem, degenerate = build_problem(cloud, radius, laplacian, options, boundary=boundary, reaction=1.0 / dt)
    steps = int(round(1.0 / dt))
    if abs(steps * dt - 1.0) > 1e-9:
        raise ValueError(f"1/dt must be an integer (got dt = {dt})")
    u = flower_u(x, 0.0)
    iterations, seconds, solvers = [], 0.0, set()
    for k in range(1, steps + 1):
        t = k * dt
        rhs = np.where(robin, flower_robin(x, normal, t), -u / dt - flower_source(x, t))
        u, info = solve(problem, rhs, x0=u)
        iterations.append(info.iterations)
        seconds += info.seconds
        solvers.add(info.solver)
    stats = {
        "iterations": float(np.mean(iterations)),
        "max_iterations": int(np.max(iterations)),
        "seconds": seconds,
        "solver": "+".join(sorted(solvers)),
        "degenerate": degenerate,
    }
    return u, stats


# ---- convergence series ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Variant:
    """A line of a chart: a Laplacian and extra PoissonProblem options."""

    label: str
    laplacian: str
    options: tuple = ()


MAIN = tuple(Variant(v, v) for v in VARIANTS)
QUICK = tuple(Variant(v, v) for v in QUICK_VARIANTS)
FLOWER_SIDE = (
    Variant("sum, (3.18) linear extrapolation", "sum", (("neumann", "linear_extrapolation"),)),
    Variant("sum, no positive-stencil clamp", "sum", (("positive_stencil", False),)),
)


@dataclass
class SeriesResult:
    """Errors (5.8) of every variant per level, with solver statistics and observed orders.

    ``iterations``: Krylov iterations of the solve (flower: mean per time step of the Δt/2 run).
    ``degenerate``: interior rows with degenerate stencils (corrections dropped, GreenwaterWarning).
    ``extra`` (flower): ``time_step``, ``time_errors``, ``richardson_errors`` per variant.
    """

    problem: str
    scatter: float
    factor: float
    deltas: list[float]
    points: list[int]
    errors: dict[str, list[float]]
    iterations: dict[str, list[float]]
    solvers: dict[str, list[str]]
    degenerate: dict[str, list[int]]
    slopes: dict[str, dict[str, float]]
    seconds: float
    extra: dict = field(default_factory=dict)


def observed_slopes(deltas, errors) -> dict[str, float]:
    """Least-squares slopes of log(error) vs log(Δ): all levels, the 3 coarsest and the 3 finest."""
    d, e = np.asarray(deltas, dtype=float), np.asarray(errors, dtype=float)
    ok = np.isfinite(e) & (e > 0)
    d, e = d[ok], e[ok]
    if len(d) < 2:
        return {"all": float("nan"), "coarse": float("nan"), "fine": float("nan")}
    k = min(SLOPE_LEVELS, len(d))
    return {"all": fitted_slope(d, e), "coarse": fitted_slope(d[:k], e[:k]), "fine": fitted_slope(d[-k:], e[-k:])}


def run_series(problem: str, scatter: float, factor: float, deltas, variants, seed: int, dt: float | None = None) -> SeriesResult:
    """Solves ``problem`` on one cloud per level with every variant."""
    start = time.perf_counter()
    labels = [v.label for v in variants]
    errors = {v: [] for v in labels}
    iterations = {v: [] for v in labels}
    solvers = {v: [] for v in labels}
    degenerate = {v: [] for v in labels}
    time_errors = {v: [] for v in labels}
    richardson = {v: [] for v in labels}
    points = []
    for delta in deltas:
        cloud = make_cloud(problem, delta, scatter, seed)
        points.append(int(len(cloud.points)))
        radius = factor * delta
        if problem != "flower":
            data = steady_data(problem, cloud)
        for v in variants:
            options = dict(v.options)
            if problem == "flower":
                exact = flower_u(cloud.points, 1.0)
                coarse, _ = diffusion(cloud, radius, v.laplacian, options, dt)
                fine, stats = diffusion(cloud, radius, v.laplacian, options, dt / 2)
                errors[v.label].append(relative_error(fine, exact))
                time_errors[v.label].append(float(np.linalg.norm(fine - coarse) / np.linalg.norm(exact)))
                richardson[v.label].append(relative_error(2 * fine - coarse, exact))
                iterations[v.label].append(stats["iterations"])
                solvers[v.label].append(stats["solver"])
                degenerate[v.label].append(stats["degenerate"])
            else:
                prob, n_warn = build_problem(cloud, radius, v.laplacian, options, boundary=cloud.boundary, **data["coefficients"])
                u, info = solve(prob, data["rhs"])
                errors[v.label].append(relative_error(u, data["exact"]))
                iterations[v.label].append(info.iterations)
                solvers[v.label].append(info.solver)
                degenerate[v.label].append(n_warn)
    result = SeriesResult(
        problem, scatter, factor, list(deltas), points, errors, iterations, solvers, degenerate,
        {v: observed_slopes(deltas, errors[v]) for v in labels}, time.perf_counter() - start,
    )
    if problem == "flower":
        result.extra = {
            "time_step": dt / 2,
            "reference_time_step": dt,
            "robin_form": ROBIN_FORM,
            "time_errors": time_errors,
            "richardson_errors": richardson,
            "richardson_slopes": {v: observed_slopes(deltas, richardson[v]) for v in labels},
        }
    return result


def series_plan(quick: bool) -> list[tuple[str, float, float, tuple, tuple]]:
    """(problem, c, h/Δ, levels, variants) of the full study or of ``--quick``."""
    plan = []
    for problem in PROBLEMS:
        deltas = (QUICK_DELTAS if quick else DELTAS)[problem]
        if problem in ("square", "star"):
            pairs = [PAIRS[1]] if quick else PAIRS
        else:
            pairs = [(c, CONSTANT_H) for c in ((0.6,) if quick else SCATTERS)]
        for c, h in pairs:
            plan.append((problem, c, h, deltas, QUICK if quick else MAIN))
            if problem == "flower" and not quick and c == 0.6:
                plan.append((problem, c, h, deltas, FLOWER_SIDE))
    return plan


# ---- solver study (figure 5.14) ----------------------------------------------------------------------
@dataclass
class SolverRun:
    """One (method, variant) of the solver study. Times are seconds of the Krylov solve."""

    method: str
    variant: str
    storage: str
    matrix_free: bool
    status: str
    message: str
    iterations: int
    applications: int
    residual: float
    final_error: float
    seconds: float
    setup_seconds: float
    error_history: list[float]
    residual_history: list[float]

    @property
    def label(self) -> str:
        if self.variant != "sum":
            return LABELS[self.variant]
        if not self.matrix_free:
            return LABELS["sum"] + ", CSR per solve"
        return LABELS["sum"] + (", matrix-free" if self.storage == "matrix_free" else ", stored")

    def cumulative_seconds(self) -> np.ndarray:
        """Estimated time after each iteration k = 1 ... iterations: t_0 + (t − t_0) k / iterations."""
        k = np.arange(1, len(self.error_history) + 1)
        if self.iterations == 0:
            return np.full(len(k), self.seconds)
        return self.setup_seconds + (self.seconds - self.setup_seconds) * k / self.iterations


def solver_configurations(variants) -> list[tuple[str, str, bool]]:
    """(variant, storage, matrix_free) of the solver study: every variant with the library's default
    operator, and the sum version also fully matrix-free and as a CSR matrix assembled per solve."""
    out = []
    for v in variants:
        out.append((v, "stored", True))
        if v == "sum":
            out += [("sum", "matrix_free", True), ("sum", "stored", False)]
    return out


def run_solver_study(variants, repeats: int, seed: int) -> dict:
    """Every Krylov method × configuration on the square problem (Δ = 0.025, c = 60 %, h = 2.7 Δ)."""
    s = SOLVER_STUDY
    cloud = make_cloud("square", s["delta"], s["scatter"], seed)
    data = steady_data("square", cloud)
    rhs, exact = data["rhs"], data["exact"]
    runs = []
    for variant, storage, matrix_free in solver_configurations(variants):
        options = {"storage": storage} if variant == "sum" else {}
        problem, _ = build_problem(cloud, s["factor"] * s["delta"], variant, options, boundary=cloud.boundary)
        for method in METHODS:
            kw = dict(solver=method, tol=s["tol"], max_iterations=s["max_iterations"], matrix_free=matrix_free, raise_on_failure=False)
            traced = problem.solve(rhs, exact=exact, **kw)
            seconds = min(problem.solve(rhs, **kw).seconds for _ in range(repeats))
            # A zero-iteration solve from the converged solution: set-up and initial residual.
            zero = {**kw, "tol": 1.0, "max_iterations": 1}
            setup = min(problem.solve(rhs, x0=traced.u, **zero).seconds for _ in range(repeats))
            runs.append(
                SolverRun(
                    method, variant, storage, matrix_free, traced.status, traced.message, traced.iterations,
                    traced.applications, float(traced.residual), relative_error(traced.u, exact), seconds,
                    min(setup, seconds), [float(e) for e in traced.error_history],
                    [float(r) for r in traced.residual_history],
                )
            )
    return {**s, "points": int(len(cloud.points)), "repeats": repeats, "runs": runs}


# ---- charts ------------------------------------------------------------------------------------------
def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


COLOURS = {v: f"C{k}" for k, v in enumerate(VARIANTS)}


def _colour(label: str) -> str:
    return COLOURS.get(label, "0.35")


CLIP = 3.0
"""Errors above this (diverged solutions) are drawn at the top edge of the chart with a ▲."""


def plot_series(results: list[SeriesResult], path: Path) -> None:
    """Error (5.8) against Δ, one panel per (c, h), one line per variant, with slopes 1 and 2."""
    plt = _pyplot()
    from matplotlib.ticker import NullFormatter

    panels = sorted({(r.scatter, r.factor) for r in results})
    fig, axes = plt.subplots(1, len(panels), figsize=(4.8 * len(panels), 4.3), squeeze=False, sharey=True)
    clipped_any = False
    for ax, key in zip(axes[0], panels):
        group = [r for r in results if (r.scatter, r.factor) == key]
        off_scale = []
        for res in group:
            deltas = np.asarray(res.deltas)
            for k, (label, errs) in enumerate(res.errors.items()):
                side = label not in COLOURS
                colour = _colour(label) if not side else f"C{5 + k}"
                errs = np.asarray(errs, dtype=float)
                high = ~(errs <= CLIP)  # also NaN
                ax.loglog(
                    deltas, np.where(high, CLIP, errs), marker="o" if not side else "s", ms=4, ls="--" if side else "-",
                    color=colour, label=LABELS.get(label, label),
                )
                if high.any():
                    ax.loglog(deltas[high], np.full(high.sum(), CLIP), ls="none", marker="^", ms=9, color=colour)
                    off_scale += [f"{label}, Δ = {d:g}: {e:.1e}" for d, e in zip(deltas[high], errs[high])]
        if off_scale:
            clipped_any = True
            ax.text(0.03, 0.97, "diverged (▲, off scale):\n" + "\n".join(off_scale), transform=ax.transAxes,
                    fontsize=6.5, va="top")
            if res.problem == "flower" and "sum" in res.extra.get("time_errors", {}):
                ax.loglog(deltas, res.extra["time_errors"]["sum"], color="0.5", ls=":", lw=1.2,
                          label=f"time-error estimate (sum), Δt = {res.extra['time_step']:g}")
        main = group[0]
        deltas = np.asarray(main.deltas)
        ref_err = main.errors["sum"][len(deltas) // 2]
        for order, ls in ((1, (0, (1, 3))), (2, (0, (5, 5)))):
            ax.loglog(deltas, 0.5 * ref_err * (deltas / deltas[len(deltas) // 2]) ** order, color="k", lw=0.8, ls=ls,
                      label=f"slope {order}")
        ax.set_title(f"c = {key[0]:.0%}, h = {key[1]:g}Δ")
        ax.set_xlabel("Δ")
        ax.set_xticks(deltas, [f"{d:g}" for d in deltas], fontsize=7)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.grid(True, which="both", lw=0.3)
    axes[0][0].set_ylabel("relative error (5.8)")
    if clipped_any:
        axes[0][0].set_ylim(top=CLIP * 1.5)
    axes[0][-1].legend(fontsize=7)
    shown = set(axes[0][-1].get_legend_handles_labels()[1])
    for ax in axes[0][:-1]:  # side series appear in one panel only: a legend of their own there
        handles = [(h, lab) for h, lab in zip(*ax.get_legend_handles_labels()) if lab not in shown]
        if handles:
            ax.legend(*zip(*handles), fontsize=7, loc="lower right")
    fig.suptitle(TITLES[results[0].problem])
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _runs_by_method(study: dict):
    return {m: [r for r in study["runs"] if r.method == m] for m in METHODS}


def _run_style(run: SolverRun) -> dict:
    ls = "-" if run.matrix_free and run.storage == "stored" else ("--" if run.matrix_free else ":")
    return {"color": _colour(run.variant), "ls": ls}


def plot_solver_iterations(study: dict, path: Path) -> None:
    """Relative error (5.8) per iteration, one panel per Krylov method (figure 5.14)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(METHODS), figsize=(4.0 * len(METHODS), 4.0), sharey=True)
    for ax, (method, runs) in zip(axes, _runs_by_method(study).items()):
        notes = []
        for r in runs:
            if r.error_history:
                ax.semilogy(np.arange(1, len(r.error_history) + 1), r.error_history, label=r.label, **_run_style(r))
            else:
                notes.append(f"{LABELS[r.variant]}: {r.status} at iteration {r.iterations}")
        if notes:
            ax.text(0.03, 0.03, "\n".join(sorted(set(notes))) + "\n" + runs[0].message, transform=ax.transAxes, fontsize=6,
                    va="bottom", wrap=True)
        ax.set_title(method)
        ax.set_xlabel("iteration")
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("relative error (5.8)")
    axes[-1].legend(fontsize=7)
    fig.suptitle(f"Solver convergence, square, Δ = {study['delta']:g}, c = {study['scatter']:.0%}, "
                 f"h = {study['factor']:g}Δ, N = {study['points']} (figure 5.14)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_solver_time(study: dict, path: Path) -> None:
    """Relative error against the cumulative solve time, one panel per Krylov method."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(METHODS), figsize=(4.0 * len(METHODS), 4.0), sharey=True, sharex=True)
    for ax, (method, runs) in zip(axes, _runs_by_method(study).items()):
        for r in runs:
            if r.error_history:
                ax.loglog(r.cumulative_seconds() * 1e3, r.error_history, label=r.label, **_run_style(r))
        if not any(r.error_history for r in runs):
            ax.text(0.03, 0.03, f"{runs[0].status} at iteration {runs[0].iterations} for every variant:\n{runs[0].message}",
                    transform=ax.transAxes, fontsize=6, va="bottom")
        ax.set_title(method)
        ax.set_xlabel("time (ms, 1 thread): t0 + (t − t0) k / iterations")
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("relative error (5.8)")
    axes[-1].legend(fontsize=7)
    fig.suptitle("Error against wall time of the Krylov solve (square, Δ = 0.025, c = 60 %, h = 2.7Δ)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_solver_tradeoff(study: dict, path: Path) -> None:
    """Final error against the solve time, one marker per method, one colour per variant."""
    plt = _pyplot()
    markers = dict(zip(METHODS, "Xosd^"))
    fig, ax = plt.subplots(figsize=(7.2, 5.0))
    for r in study["runs"]:
        plain = r.matrix_free and r.storage == "stored"
        face = _colour(r.variant) if plain else "none"
        ax.loglog(r.seconds * 1e3, r.final_error, ls="none", marker=markers[r.method], ms=8 if plain else 11,
                  mec=_colour(r.variant), mfc=face, mew=1.0 if r.matrix_free else 2.0)
    for v in dict.fromkeys(r.variant for r in study["runs"]):
        ax.plot([], [], ls="none", marker="s", color=_colour(v), label=LABELS[v] + (", stored" if v == "sum" else ""))
    if "sum" in {r.variant for r in study["runs"]}:
        ax.plot([], [], ls="none", marker="s", ms=11, mfc="none", mec=_colour("sum"), label="sum, matrix-free (open)")
        ax.plot([], [], ls="none", marker="s", ms=11, mfc="none", mec=_colour("sum"), mew=2.0, label="sum, CSR per solve (open, thick)")
    for m, mk in markers.items():
        ax.plot([], [], ls="none", marker=mk, color="0.3", label=m)
    ax.set_xlabel(f"Krylov solve time (ms, least of {study['repeats']}, 1 thread)")
    ax.set_ylabel("final relative error (5.8)")
    ax.set_title("Speed versus accuracy (square, Δ = 0.025, c = 60 %, h = 2.7Δ)\n"
                 "CG breaks down at iteration 0 (error 1)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ---- tables ------------------------------------------------------------------------------------------
def format_series(res: SeriesResult) -> str:
    head = f"{TITLES[res.problem]}: c = {res.scatter:.0%}, h = {res.factor:g}Δ ({res.seconds:.1f} s)"
    if res.problem == "flower":
        head += f", implicit Euler Δt = {res.extra['time_step']:g} (Robin row {ROBIN_FORM})"
    cols = "".join(f"{d:>10.4g}" for d in res.deltas)
    lines = [head, f"  {'Δ':<34}{cols}   order: all coarse  fine", f"  {'N':<34}" + "".join(f"{n:>10d}" for n in res.points)]
    for v, errs in res.errors.items():
        s = res.slopes[v]
        lines.append(f"  {v:<34}" + "".join(f"{e:>10.2e}" for e in errs) + f"   {s['all']:>10.2f}{s['coarse']:>7.2f}{s['fine']:>6.2f}")
        lines.append(f"  {'  iterations':<34}" + "".join(f"{i:>10.1f}" for i in res.iterations[v]))
        if res.problem == "flower":
            r = res.extra["richardson_slopes"][v]
            lines.append(f"  {'  Richardson (space only)':<34}" + "".join(f"{e:>10.2e}" for e in res.extra["richardson_errors"][v])
                         + f"   {r['all']:>10.2f}{r['coarse']:>7.2f}{r['fine']:>6.2f}")
            lines.append(f"  {'  time-error estimate':<34}" + "".join(f"{e:>10.2e}" for e in res.extra["time_errors"][v]))
        odd = sorted({s for s in res.solvers[v] if s != "qmrcgstab"})
        if odd:
            lines.append(f"  {'  solvers used':<34}" + "  ".join(res.solvers[v]))
    return "\n".join(lines)


def format_solver_study(study: dict) -> str:
    lines = [
        f"Solver study (figure 5.14): square, Δ = {study['delta']:g}, c = {study['scatter']:.0%}, h = {study['factor']:g}Δ, "
        f"N = {study['points']}, tol {study['tol']:g}; seconds = least of {study['repeats']} solves without exact=",
        f"  {'variant':<28}{'method':<11}{'status':<11}{'iters':>6}{'apps':>6}{'error':>11}{'ms':>9}{'setup ms':>10}",
    ]
    for r in study["runs"]:
        lines.append(f"  {r.label:<28}{r.method:<11}{r.status:<11}{r.iterations:>6d}{r.applications:>6d}"
                     f"{r.final_error:>11.3e}{r.seconds * 1e3:>9.2f}{r.setup_seconds * 1e3:>10.2f}")
    return "\n".join(lines)


def orders_table(series: list[SeriesResult]) -> dict:
    """Observed orders of the sum Laplacian per problem and scatter level."""
    out = {}
    for r in series:
        if "sum" not in r.errors:
            continue
        entry = dict(r.slopes["sum"])
        entry["factor"] = r.factor
        if r.problem == "flower":
            entry["richardson"] = r.extra["richardson_slopes"]["sum"]
        out.setdefault(r.problem, {})[f"c{round(r.scatter * 100):02d}"] = entry
    return out


def format_orders(orders: dict) -> str:
    lines = ["Observed orders of the sum Laplacian (least-squares slope of log error vs log Δ)",
             f"  {'problem':<8}{'c':>5}{'h/Δ':>6}{'all':>7}{'coarse':>8}{'fine':>7}"]
    for problem, by_c in orders.items():
        for c, o in by_c.items():
            lines.append(f"  {problem:<8}{c[1:] + '%':>5}{o['factor']:>6g}{o['all']:>7.2f}{o['coarse']:>8.2f}{o['fine']:>7.2f}")
    return "\n".join(lines)


# ---- driver ------------------------------------------------------------------------------------------
NOTES = [
    "Robin rows use neumann='finite_difference' (3.17): the library's default Taylor form (3.19)/(3.59) "
    "takes the Laplacian at the parent as rhs[parent]/beta[parent], which is wrong when reaction != 0 "
    "(rhs = -u_old/dt in an implicit step) and when beta varies (it omits grad(beta).grad(u)/beta); "
    "with reaction = 1/dt the implicit-Euler solution grows without bound as dt shrinks.",
    "The sum Laplacian with the positive-stencil clamp of §3.6.2 is inconsistent in the rows next to the "
    "boundary; with Dirichlet points the error stays second order, with Robin rows it dominates "
    "(see the flower side series without the clamp).",
    "CG breaks down at iteration 0 on every variant: rows are normalised to a diagonal of -1, and the matrix is "
    "neither symmetric nor positive definite.",
    "solve(matrix_free=False) assembles the CSR matrix on every call, inside sol.seconds; the default "
    "matrix_free=True already uses the stored (sum) or assembled (other variants) operator.",
]


def run_study(output: Path, quick: bool, seed: int = 1, repeats: int = 5) -> dict:
    """Runs the four problems and the solver study, writes the charts and summary.json."""
    output.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    previous_threads = gw.num_threads()
    gw.set_num_threads(1)
    try:
        series = []
        for problem, c, h, deltas, variants in series_plan(quick):
            dt = (QUICK_TIME_STEP if quick else TIME_STEP) if problem == "flower" else None
            res = run_series(problem, c, h, deltas, variants, seed, dt)
            print(format_series(res), flush=True)
            series.append(res)
        study = run_solver_study(QUICK_VARIANTS if quick else VARIANTS, 2 if quick else repeats, seed)
        print(format_solver_study(study), flush=True)
    finally:
        gw.set_num_threads(previous_threads)
    charts = []
    for problem in PROBLEMS:
        path = output / f"bvp_{problem}.png"
        plot_series([r for r in series if r.problem == problem], path)
        charts.append(path.name)
    for name, plot in (("solver_iterations", plot_solver_iterations), ("solver_time", plot_solver_time),
                       ("solver_tradeoff", plot_solver_tradeoff)):
        plot(study, output / f"{name}.png")
        charts.append(f"{name}.png")
    orders = orders_table(series)
    print(format_orders(orders))
    summary = {
        "study": "thesis §5.1.2: boundary value problems in strong form on scattered point clouds",
        "error": "relative RMS error (5.8) over all points of the cloud",
        "orders_definition": f"least-squares slope of log(error) vs log(delta): all levels, {SLOPE_LEVELS} coarsest, {SLOPE_LEVELS} finest",
        "quick": quick,
        "seed": seed,
        "threads": 1,
        "linear_solver": {"method": "qmrcgstab (fallback gmres, then direct in 2D)", "tol": TOL, "max_iterations": MAX_ITERATIONS,
                          "preconditioner": "jacobi", "operators": "library defaults (sum: stored coefficients)"},
        "flower": {"alpha": ALPHA, "robin_form": ROBIN_FORM, "time_step": (QUICK_TIME_STEP if quick else TIME_STEP) / 2,
                   "source_g": "u_t - lap u = 0"},
        "kernels": {v: dict(zip(("laplacian", "gradient"), gw.default_kernels(v))) for v in VARIANTS},
        "build": gw.build_info(),
        "orders_sum": orders,
        "series": [asdict(r) for r in series],
        "solver_study": {**{k: v for k, v in study.items() if k != "runs"},
                         "runs": [asdict(r) | {"label": r.label} for r in study["runs"]]},
        "charts": charts,
        "notes": NOTES,
        "wall_seconds": time.perf_counter() - start,
    }
    (output / "summary.json").write_text(json.dumps(summary, indent=1))
    print(f"wrote {len(charts)} charts and summary.json to {output} in {summary['wall_seconds']:.0f} s")
    return summary


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="greenwater study bvp", description=__doc__.split("\n\n")[0])
    p.add_argument("--output", type=Path, default=Path("results/bvp"), help="directory for charts and summary.json")
    p.add_argument("--quick", action="store_true", help="c = 60 %% only, sum and naive, three coarse levels per problem")
    p.add_argument("--seed", type=int, default=1, help="seed of the scattered clouds")
    p.add_argument("--repeats", type=int, default=5, help="timed solves per (method, variant) in the solver study")
    args = p.parse_args(argv)
    if args.repeats < 1:
        p.error("--repeats must be at least 1")
    run_study(args.output, args.quick, args.seed, args.repeats)
    return 0
