"""greenwater.PoissonProblem as a user calls it: set-up errors, storage modes agree, matrix
export, solver failure reported, singular systems warned, benchmark smoke test."""

import numpy as np
import pytest
import scipy.sparse.linalg as spl

import greenwater as gw


@pytest.fixture(scope="module")
def square():
    cloud = gw.clouds.fill(gw.clouds.unit_box(2), 0.04, scatter=0.6, seed=2)
    x = cloud.points
    u = np.exp(x[:, 0]) * np.sin(x[:, 1]) + x[:, 0] * x[:, 1]  # harmonic
    rhs = np.where(cloud.interior, 0.0, u)
    return cloud, u, rhs


def test_storage_modes_and_matrix_agree(square):
    cloud, u, rhs = square
    h = 2.7 * cloud.spacing
    stored = gw.PoissonProblem(cloud.points, h, cloud.boundary)
    free = gw.PoissonProblem(cloud.points, h, cloud.boundary, storage="matrix_free")
    assert free.matrix_free and not stored.matrix_free
    v = np.random.default_rng(1).standard_normal(len(u))
    np.testing.assert_allclose(stored.apply(v), free.apply(v), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(stored.matrix() @ v, stored.apply(v), rtol=1e-12, atol=1e-12)
    s1 = stored.solve(rhs, tol=1e-10)
    s2 = free.solve(rhs, tol=1e-10)
    direct = spl.spsolve(stored.matrix().tocsc(), stored.rhs_vector(rhs))
    np.testing.assert_allclose(s1.u, direct, atol=1e-8)
    np.testing.assert_allclose(s2.u, direct, atol=1e-8)
    assert np.linalg.norm(s1.u - u) / np.linalg.norm(u) < 5e-3


def test_warm_start_and_failure_reporting(square):
    cloud, u, rhs = square
    p = gw.PoissonProblem(cloud.points, 2.7 * cloud.spacing, cloud.boundary)
    s = p.solve(rhs, tol=1e-10)
    again = p.solve(rhs, tol=1e-10, x0=s.u)
    assert again.iterations <= 1
    with pytest.raises(gw.SolverError, match="did not converge"):
        p.solve(rhs, solver="gmres", tol=1e-12, max_iterations=3)
    r = p.solve(rhs, solver="gmres", tol=1e-12, max_iterations=3, raise_on_failure=False)
    assert not r.converged and r.status == "max_iterations" and r.iterations == 3


def test_singular_neumann_only_problem_warns():
    cloud = gw.clouds.fill(gw.clouds.unit_box(2), 0.1, conditions="neumann")
    with pytest.warns(gw.GreenwaterWarning, match="singular"):
        p = gw.PoissonProblem(cloud.points, 2.7 * cloud.spacing, cloud.boundary)
    assert p.singular


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"laplacian": "fancy"}, ValueError, "unknown laplacian"),
        ({"neumann": "mirror"}, ValueError, "unknown neumann form"),
        ({"storage": "disk"}, ValueError, "storage must be"),
        ({"beta": -np.ones(1)}, ValueError, "beta must have shape"),
    ],
)
def test_bad_arguments(square, kwargs, error, match):
    cloud, _, _ = square
    with pytest.raises(error, match=match):
        gw.PoissonProblem(cloud.points, 2.7 * cloud.spacing, cloud.boundary, **kwargs)


def test_boundary_validation(square):
    cloud, _, rhs = square
    b = cloud.boundary
    with pytest.raises(ValueError, match="unknown kinds"):
        gw.PoissonProblem(cloud.points, 0.1, gw.Boundary(np.where(cloud.interior, "interior", "wall")))
    kind = b.kind.copy()
    kind[~cloud.interior] = 2  # Neumann without normals and parents
    with pytest.raises(ValueError, match="need boundary.normal and boundary.parent"):
        gw.PoissonProblem(cloud.points, 0.1, gw.Boundary(kind))
    p = gw.PoissonProblem(cloud.points, 0.1, b)
    with pytest.raises(ValueError, match="unknown solver"):
        p.solve(rhs, solver="lu")
    with pytest.raises(TypeError, match="dtype"):
        p.solve(rhs.astype(np.float32))


def test_poisson_benchmark_smoke(tmp_path):
    from greenwater.benchmarks import poisson

    out = tmp_path / "b.json"
    assert poisson.main(["--sizes", "3000", "--dims", "2", "3", "--repeats", "1", "--json", str(out)]) == 0
    import json

    report = json.loads(out.read_text())
    assert len(report["results"]) == 2
    for r in report["results"]:
        for kind in ("stored", "matrix_free", "csr", "scipy"):
            assert r["apply"][kind]["rows_per_s"] > 0
        assert r["solve"]["bicgstab"]["converged"]
