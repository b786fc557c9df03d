"""The §5.1.2 boundary value problems study: manufactured solutions, the linear solves behind
it, and the convergence the quick study observes. One quick study run (through the CLI)
feeds the smoke test and the convergence checks."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
import scipy.sparse.linalg as spla

import greenwater as gw
from greenwater import cli
from greenwater.studies import boundary_value_problems as bvp

STEP = 1e-4
"""Finite-difference step of the checks of the exact solutions: the truncation (STEP² u''''/12)
and round-off (eps u / STEP²) errors both stay below 1e-6 of the checked quantity's scale,
while a wrong term of an analytic expression is O(1) of it."""


# ---- manufactured solutions --------------------------------------------------------------------------
def flux_divergence(u, beta, x, step=STEP):
    """Central differences of div(beta grad u): sum_k [beta(x+s/2)(u(x+s)-u(x)) - beta(x-s/2)(u(x)-u(x-s))] / s²."""
    out = np.zeros(len(x))
    for e in np.eye(x.shape[1]) * step:
        out += beta(x + e / 2) * (u(x + e) - u(x)) - beta(x - e / 2) * (u(x) - u(x - e))
    return out / step**2


def star_points(n, seed):
    """Points inside the star r(θ) = 0.5 + 0.2 sin 5θ."""
    rng = np.random.default_rng(seed)
    theta = rng.uniform(0, 2 * np.pi, n)
    r = rng.uniform(0, 1, n) * (0.5 + 0.2 * np.sin(5 * theta))
    return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=1)


def test_star_source_matches_finite_differences_of_u():
    x = star_points(300, seed=1)
    f = bvp.star_f(x)
    fd = flux_divergence(bvp.star_u, bvp.star_beta, x)
    np.testing.assert_allclose(f, fd, atol=1e-5 * np.abs(f).max())
    # The pieces handed to the solver: the exact gradient of beta, and beta itself.
    grad = np.stack([(bvp.star_beta(x + e) - bvp.star_beta(x - e)) / (2 * STEP) for e in np.eye(2) * STEP], axis=1)
    np.testing.assert_allclose(bvp.star_beta_gradient(x), grad, atol=1e-6)
    np.testing.assert_allclose(bvp.star_beta(x), 2 + np.sin(x[:, 0] * x[:, 1]))


def test_sphere_source_matches_finite_differences_of_u():
    rng = np.random.default_rng(2)
    direction = rng.normal(size=(300, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    x = 0.5 + 0.3 * np.cbrt(rng.uniform(0, 1, (300, 1))) * direction  # inside the sphere
    f = bvp.sphere_f(x)
    fd = flux_divergence(bvp.sphere_u, bvp.sphere_beta, x)
    np.testing.assert_allclose(f, fd, atol=1e-5 * np.abs(f).max())
    grad = np.stack([(bvp.sphere_beta(x + e) - bvp.sphere_beta(x - e)) / (2 * STEP) for e in np.eye(3) * STEP], axis=1)
    np.testing.assert_allclose(bvp.sphere_beta_gradient(x), grad, atol=1e-8)
    # beta = xyz is positive in the whole sphere |x - (1/2, 1/2, 1/2)| < 0.3.
    assert bvp.sphere_beta(x).min() > 0.2**3 - 1e-12


def test_flower_solution_solves_the_heat_equation_with_zero_source():
    x = np.random.default_rng(4).uniform(-np.pi, np.pi, (300, 2))
    for t in (0.0, 0.3, 1.0):
        u = lambda p, t=t: bvp.flower_u(p, t)  # noqa: E731
        dudt = (bvp.flower_u(x, t + STEP) - bvp.flower_u(x, t - STEP)) / (2 * STEP)
        lap = flux_divergence(u, lambda p: np.ones(len(p)), x)
        np.testing.assert_allclose(bvp.flower_dudt(x, t), dudt, atol=1e-6)
        np.testing.assert_allclose(bvp.flower_laplacian(x, t), lap, atol=1e-5)
        np.testing.assert_allclose(bvp.flower_source(x, t), dudt - lap, atol=1e-5)
        assert np.abs(bvp.flower_laplacian(x, t)).max() > 0.1  # g = 0 is not 0 = 0
        # Robin value: the directional derivative along n plus alpha u.
        n = np.random.default_rng(5).normal(size=x.shape)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        dn = (bvp.flower_u(x + STEP * n, t) - bvp.flower_u(x - STEP * n, t)) / (2 * STEP)
        np.testing.assert_allclose(bvp.flower_robin(x, n, t), dn + bvp.ALPHA * bvp.flower_u(x, t), atol=1e-6)


def test_clouds_of_the_four_problems():
    for problem, delta in (("square", 0.1), ("star", 0.05), ("flower", 0.4), ("sphere", 0.05)):
        cloud = bvp.make_cloud(problem, delta, 0.6, seed=1)
        boundary = cloud.kind != 0
        assert boundary.any() and cloud.interior.sum() > boundary.sum()
        expected = gw.poisson.KINDS["robin" if problem == "flower" else "dirichlet"]
        assert set(np.unique(cloud.kind[boundary])) == {expected}
    # Flower: the Robin normals point out of the region (phi grows along them).
    cloud = bvp.make_cloud("flower", 0.2, 0.6, seed=1)
    rob = cloud.kind == bvp.ROBIN
    phi = gw.clouds.flower_phi
    assert (phi(cloud.points[rob] + 1e-3 * cloud.normal[rob]) > phi(cloud.points[rob])).all()


# ---- linear solves ---------------------------------------------------------------------------------
def _case(name: str, storage: str):
    """(problem, rhs) for the sum version on a small cloud of each kind of problem."""
    if name == "flower":  # Robin rows and a reaction term: one implicit-Euler step
        cloud, dt = bvp.make_cloud("flower", 0.2, 0.6, seed=1), 0.01
        rob = cloud.kind == bvp.ROBIN
        boundary = gw.Boundary(cloud.kind, cloud.normal, cloud.parent, np.where(rob, bvp.ALPHA, 0.0))
        problem = gw.PoissonProblem(cloud.points, 2.7 * 0.2, boundary=boundary, reaction=1 / dt,
                                    neumann=bvp.ROBIN_FORM, storage=storage)
        rhs = np.where(rob, bvp.flower_robin(cloud.points, cloud.normal, dt), -bvp.flower_u(cloud.points, 0.0) / dt)
        return problem, rhs
    cloud = bvp.make_cloud(name, 0.05, 0.6, seed=1)
    data = bvp.steady_data(name, cloud)
    problem = gw.PoissonProblem(cloud.points, 2.7 * 0.05, boundary=cloud.boundary, storage=storage, **data["coefficients"])
    return problem, data["rhs"]


def residual(A, u, b) -> float:
    return float(np.linalg.norm(A @ u - b))


def inverse_norm(A) -> float:
    """||A^-1||_2 (1 / the least singular value of A): the largest singular value of A^-1 by
    ARPACK on LU solves. ARPACK converges from below, to ``tol``; the factor 1 + 1e-6 covers that."""
    lu = spla.splu(A.tocsc())
    n = A.shape[0]
    inverse = spla.LinearOperator((n, n), matvec=lu.solve, rmatvec=lambda y: lu.solve(y, trans="T"), dtype=float)
    top = spla.svds(inverse, k=1, tol=1e-10, return_singular_vectors=False, random_state=0)[0]
    return float(top) * (1 + 1e-6)


@pytest.mark.parametrize("name,storage", [("square", "stored"), ("square", "matrix_free"), ("star", "stored"), ("flower", "stored")])
def test_matrix_free_assembled_and_direct_solutions_agree(name, storage):
    tol = 1e-10
    problem, rhs = _case(name, storage)
    A, b = problem.matrix(), problem.rhs_vector(rhs)
    x = np.random.default_rng(0).random(problem.size)
    # The operator applied by the solver is the matrix handed out (same coefficients, summed in another order).
    np.testing.assert_allclose(problem.apply(x), A @ x, rtol=0, atol=1e-13 * np.abs(A @ x).max())
    direct = spla.spsolve(A.tocsc(), b)
    inv_norm = inverse_norm(A)
    solutions = []
    for matrix_free in (True, False):
        sol = problem.solve(rhs, tol=tol, max_iterations=2000, matrix_free=matrix_free)
        assert sol.converged and sol.residual <= tol
        assert residual(A, sol.u, b) <= tol * np.linalg.norm(b)  # the true residual, not the recurrence's
        # Forward error bound: ||u - u_d|| <= ||A^-1|| (||A u - b|| + ||A u_d - b||).
        bound = (residual(A, sol.u, b) + residual(A, direct, b)) * inv_norm
        assert np.linalg.norm(sol.u - direct) <= bound
        assert bound <= 1e-7 * np.linalg.norm(direct)  # "to solver tolerance": the bound itself is small
        solutions.append(sol.u)
    bound = (residual(A, solutions[0], b) + residual(A, solutions[1], b)) * inv_norm
    assert np.linalg.norm(solutions[0] - solutions[1]) <= bound


@pytest.fixture(scope="module")
def square_c60():
    """The problem of figure 5.14 (Δ = 0.025, c = 60 %, h = 2.7 Δ), its direct solution and ||A^-1||."""
    s = bvp.SOLVER_STUDY
    cloud = bvp.make_cloud("square", s["delta"], s["scatter"], seed=1)
    data = bvp.steady_data("square", cloud)
    problem = gw.PoissonProblem(cloud.points, s["factor"] * s["delta"], boundary=cloud.boundary)
    A, b = problem.matrix(), problem.rhs_vector(data["rhs"])
    direct = spla.spsolve(A.tocsc(), b)
    return problem, data, A, b, direct, inverse_norm(A)


@pytest.mark.parametrize("method", [m for m in gw.SOLVERS if m != "cg"])
def test_each_krylov_method_converges_on_the_c60_square(square_c60, method):
    problem, data, A, b, direct, inv_norm = square_c60
    tol = 1e-10
    sol = problem.solve(data["rhs"], solver=method, tol=tol, max_iterations=1000, exact=data["exact"])
    assert sol.converged and sol.residual <= tol
    assert residual(A, sol.u, b) <= tol * np.linalg.norm(b)
    assert np.linalg.norm(sol.u - direct) <= (residual(A, sol.u, b) + residual(A, direct, b)) * inv_norm
    # The error history of figure 5.14: one entry per iteration, ending at the final error (5.8).
    assert len(sol.error_history) == sol.iterations > 10
    np.testing.assert_allclose(sol.error_history[-1], bvp.relative_error(sol.u, data["exact"]), rtol=1e-6)
    assert sol.error_history[0] > 10 * sol.error_history[-1]


def test_cg_reports_breakdown_on_the_nonsymmetric_system(square_c60):
    # The rows are normalised to a diagonal of -1 and the matrix is not symmetric: CG does not
    # apply, and must say so rather than return an unconverged vector as a solution.
    problem, data, A, *_ = square_c60
    assert abs(A - A.T).max() > 0.1 and (A.diagonal() < 0).all()
    sol = problem.solve(data["rhs"], solver="cg", tol=1e-10, raise_on_failure=False)
    assert not sol.converged and sol.status == "breakdown" and "positive definite" in sol.message


# ---- the quick study ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def quick_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("bvp")
    with warnings.catch_warnings():
        warnings.simplefilter("error", gw.GreenwaterWarning)  # the study records them itself
        assert cli.main(["study", "bvp", "--quick", "--output", str(out)]) == 0
    return out, json.loads((out / "summary.json").read_text())


def test_quick_study_writes_charts_and_summary(quick_study):
    out, summary = quick_study
    expected = [f"bvp_{p}.png" for p in bvp.PROBLEMS] + ["solver_iterations.png", "solver_time.png", "solver_tradeoff.png"]
    assert sorted(summary["charts"]) == sorted(expected)
    for name in expected:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert summary["quick"] is True
    assert sorted(summary["orders_sum"]) == sorted(bvp.PROBLEMS)
    assert {s["problem"] for s in summary["series"]} == set(bvp.PROBLEMS)
    for s in summary["series"]:
        assert set(s["errors"]) == set(bvp.QUICK_VARIANTS)
        assert all(solver == "qmrcgstab" for v in s["solvers"].values() for solver in v)
    runs = summary["solver_study"]["runs"]
    assert len(runs) == len(gw.SOLVERS) * len(bvp.solver_configurations(list(bvp.QUICK_VARIANTS)))
    for r in runs:
        if r["method"] == "cg":
            assert r["status"] == "breakdown"
        else:
            assert r["status"] == "converged" and len(r["error_history"]) == r["iterations"] and r["seconds"] > 0


# Least-squares orders of the sum Laplacian on the quick levels (c = 60 %, h = 2.7 Δ, seed 1),
# measured: square 1.95, star 1.48, flower 0.96, sphere 2.03. The bounds sit below them with
# room for rounding, and above what a broken discretisation gives.
ORDER_BOUNDS = {
    # Second-order consistent WLS rows with exact Dirichlet values: 2; a first-order result fails.
    "square": 1.5,
    "sphere": 1.5,
    # Variable beta on an irregular boundary: the scattered boundary layer lowers the order to
    # about 1.5; a wrong grad(beta) term or beta would stall the error (order ~ 0), a first-order
    # treatment near the boundary gives 1.
    "star": 1.2,
    # Robin rows by the one-sided difference (3.17) are first order, and implicit Euler adds a
    # time-error floor of ~3 % at Δt = 0.02: order ~1. A wrong Robin value or normal stalls the error.
    "flower": 0.8,
}


@pytest.mark.parametrize("problem", bvp.PROBLEMS)
def test_sum_laplacian_error_decreases_under_refinement(quick_study, problem):
    _, summary = quick_study
    (series,) = [s for s in summary["series"] if s["problem"] == problem]
    errors = np.asarray(series["errors"]["sum"])
    assert (np.diff(errors) < 0).all(), errors
    assert summary["orders_sum"][problem]["c60"]["all"] > ORDER_BOUNDS[problem]
    assert series["slopes"]["sum"]["all"] == summary["orders_sum"][problem]["c60"]["all"]
    if problem == "flower":
        # The time step does not dominate: the estimated time error is under half the error.
        assert (np.asarray(series["extra"]["time_errors"]["sum"]) < 0.5 * errors).all()
