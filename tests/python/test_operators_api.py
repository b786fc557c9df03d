"""The Python API of greenwater.Operators as a user calls it: exactness on linear and
quadratic fields, neighbour lists, zero-copy views, determinism, and clear errors."""

import warnings

import numpy as np
import pytest

import greenwater as gw
from greenwater import _core
from conftest import interior, lattice


def tolerance(dtype) -> float:
    return 5e-3 if dtype == np.float32 else 1e-9


def n_for(dim: int) -> int:
    return 24 if dim == 2 else 10


def test_version_and_backends():
    assert gw.__version__.count(".") == 2
    assert gw.backends()[0] == "openmp"
    info = gw.build_info()
    assert "openmp" in info["compiled_backends"]
    assert set(gw.backends()) <= set(info["compiled_backends"])


def test_gradient_divergence_curl_exact_on_linear_fields(config):
    dim, dtype = config
    n = n_for(dim)
    x = lattice(n, dim, c=0.6, seed=3, dtype=dtype)
    ops = gw.Operators(x, 2.7 / n)
    a = np.arange(1, dim + 1, dtype=np.float64) * 0.5
    A = np.arange(dim * dim).reshape(dim, dim) * 0.1 + np.eye(dim)
    f = (1.0 + x.astype(np.float64) @ a).astype(dtype)
    u = (x.astype(np.float64) @ A.T).astype(dtype)
    tol = tolerance(dtype)
    np.testing.assert_allclose(ops.gradient(f), np.broadcast_to(a, (len(x), dim)), atol=tol * 10)
    jac = ops.gradient(u)
    assert jac.shape == (len(x), dim, dim)
    np.testing.assert_allclose(jac, np.broadcast_to(A, jac.shape), atol=tol * 10)
    np.testing.assert_allclose(ops.divergence(u), np.trace(A), atol=tol * 10)
    curl = ops.curl(u)
    if dim == 2:
        assert curl.shape == (len(x),)
        np.testing.assert_allclose(curl, A[1, 0] - A[0, 1], atol=tol * 10)
    else:
        w = [A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]]
        np.testing.assert_allclose(curl, np.broadcast_to(w, curl.shape), atol=tol * 10)


@pytest.mark.parametrize("variant", ["naive", "sum", "basic_inverse", "full_inverse"])
@pytest.mark.parametrize("h_over_dx", [1.5, 2.5])
def test_laplacians_exact_on_quadratics_on_regular_grids(config, variant, h_over_dx):
    dim, dtype = config
    n = n_for(dim)
    x = lattice(n, dim, dtype=dtype)
    h = h_over_dx / n
    ops = gw.Operators(x, h)
    xd = x.astype(np.float64)
    coef = np.arange(1, dim + 1, dtype=np.float64)
    f = (0.5 + (xd**2) @ coef + 0.3 * xd[:, 0] * xd[:, 1] + xd @ np.full(dim, 0.2)).astype(dtype)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gw.GreenwaterWarning)  # corner points
        lap = ops.laplacian(f, variant)
    inner = interior(x, h, 1.0 - 1.0 / n)
    assert inner.sum() > 10
    np.testing.assert_allclose(lap[inner], 2 * coef.sum(), rtol=tolerance(dtype) * 20)


def test_vector_laplacian_is_per_component_and_reads_strided_components():
    x = lattice(20, 2, c=0.4, seed=1)
    ops = gw.Operators(x, 2.7 / 20)
    u = np.stack([np.sin(3 * x[:, 0]), x[:, 1] ** 2 * x[:, 0]], axis=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gw.GreenwaterWarning)
        lap = ops.laplacian(u, "basic_inverse")
        for a in range(2):
            np.testing.assert_array_equal(lap[:, a], ops.laplacian(np.ascontiguousarray(u[:, a]), "basic_inverse"))
            np.testing.assert_array_equal(lap[:, a], ops.laplacian(u[:, a], "basic_inverse"))  # strided view


def test_kernel_overrides_change_the_result_and_defaults_follow_the_thesis():
    assert gw.default_kernels("naive") == ("blunt", "wendland_c2")
    assert gw.default_kernels("sum") == ("spiked", "spiked")
    assert gw.default_kernels("basic_inverse") == ("spiked", "wendland_c2")
    x = lattice(20, 2, c=0.6, seed=2)
    ops = gw.Operators(x, 2.7 / 20)
    f = np.exp(x[:, 0]) * np.cos(x[:, 1])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gw.GreenwaterWarning)
        a = ops.laplacian(f, "sum")
        b = ops.laplacian(f, "sum", kernel="wendland_c2")
    assert not np.allclose(a, b)


def test_interpolation_reproduces_constants_and_converges_on_smooth_fields():
    errors = []
    for n in (16, 32, 64):
        x = lattice(n, 2, c=0.5, seed=4)
        ops = gw.Operators(x, 2.0 / n)
        at = np.random.default_rng(5).uniform(0.2, 0.8, (50, 2))
        np.testing.assert_allclose(ops.interpolate(np.full(len(x), 2.5), at), 2.5, rtol=1e-12)
        f = np.sin(2 * x[:, 0]) + x[:, 1]
        errors.append(np.abs(ops.interpolate(f, at) - (np.sin(2 * at[:, 0]) + at[:, 1])).max())
    assert errors[2] < errors[1] < errors[0]
    vec = ops.interpolate(np.stack([f, 2 * f], axis=1), at)
    np.testing.assert_allclose(vec[:, 1], 2 * vec[:, 0])


def test_interpolation_outside_the_cloud_is_nan_with_a_warning():
    x = lattice(10, 2)
    ops = gw.Operators(x, 0.25)
    with pytest.warns(gw.GreenwaterWarning, match="no point within the radius"):
        v = ops.interpolate(np.ones(len(x)), np.array([[0.5, 0.5], [5.0, 5.0]]))
    assert v[0] == pytest.approx(1.0) and np.isnan(v[1])


def test_neighbour_lists_equal_brute_force_and_do_not_depend_on_threads(config):
    dim, dtype = config
    rng = np.random.default_rng(7)
    x = rng.uniform(0, 1, (1500, dim)).astype(dtype)
    r = 0.06 if dim == 2 else 0.15
    suffix = f"{dim}{'f' if dtype == np.float32 else 'd'}"
    ref_off, ref_idx = getattr(_core, f"find_neighbours_brute_force{suffix}")(x, r)
    lists = []
    threads = gw.num_threads()
    try:
        for t in (1, 2):
            gw.set_num_threads(t)
            off, idx = gw.Operators(x, r).neighbours()
            lists.append((off.copy(), idx.copy()))
    finally:
        gw.set_num_threads(threads)
    np.testing.assert_array_equal(lists[0][0], lists[1][0])
    np.testing.assert_array_equal(lists[0][1], lists[1][1])  # same order too
    off, idx = lists[0]
    np.testing.assert_array_equal(off, ref_off)
    for i in range(len(x)):
        assert sorted(idx[off[i]:off[i + 1]]) == list(ref_idx[ref_off[i]:ref_off[i + 1]])


def test_neighbours_are_read_only_views_owned_by_the_operators():
    x = lattice(12, 2)
    ops = gw.Operators(x, 0.2)
    off, idx = ops.neighbours()
    off2, _ = ops.neighbours()
    assert np.shares_memory(off, off2)  # zero copy
    assert not off.flags.writeable
    del ops  # the arrays keep their owner alive
    assert off[-1] == len(idx)


def test_stencil_accessors():
    x = lattice(16, 3, c=0.3, seed=1)
    ops = gw.Operators(x, 2.5 / 16)
    b, o, bo = ops.renormalisation(), ops.offset(), ops.renormalised_offset()
    assert b.shape == (len(x), 3, 3) and o.shape == (len(x), 3)
    np.testing.assert_allclose(b, np.transpose(b, (0, 2, 1)), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(np.einsum("nab,nb->na", b, o), bo, rtol=1e-10, atol=1e-8)
    v = ops.neighbourhood_volume()
    inner = interior(x, 2.5 / 16, 15 / 16)
    assert v[inner].mean() > 2 * v[~inner].min()
    assert not ops.ill_conditioned().any()


def test_degenerate_neighbourhoods_warn_and_stay_finite():
    x = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0], [0.3, 0.0], [5.0, 5.0]])
    ops = gw.Operators(x, 0.25)
    assert ops.ill_conditioned().all()
    with pytest.warns(gw.GreenwaterWarning, match="without neighbours"):
        g = ops.gradient(x[:, 0] * 2.0)
    assert np.isfinite(g).all()
    np.testing.assert_allclose(g[:4, 0], 2.0, rtol=1e-4)
    for variant in gw.LAPLACIANS:
        with pytest.warns(gw.GreenwaterWarning):
            assert np.isfinite(ops.laplacian(x[:, 0] ** 2, variant)).all()


def test_morton_order_is_a_permutation():
    x = np.random.default_rng(0).uniform(0, 1, (1000, 3))
    order = gw.morton_order(x, 0.05)
    assert sorted(order) == list(range(1000))
    jumps = np.linalg.norm(np.diff(x[order], axis=0), axis=1).sum()
    assert jumps < 0.3 * np.linalg.norm(np.diff(x, axis=0), axis=1).sum()


@pytest.mark.parametrize(
    "points, radius, error, match",
    [
        (np.zeros((5, 4)), 0.1, ValueError, r"shape \(N, 2\) or \(N, 3\)"),
        (np.zeros(5), 0.1, ValueError, r"shape \(N, 2\) or \(N, 3\)"),
        (np.zeros((5, 2), dtype=np.int64), 0.1, TypeError, "float32 or float64"),
        (np.array([[0.0, 0.0], [np.nan, 1.0]]), 0.1, ValueError, "row 1"),
        (np.zeros((5, 2)), 0.0, ValueError, "radius must be positive"),
        (np.zeros((5, 2)), -1.0, ValueError, "radius must be positive"),
        (np.zeros((5, 2)), float("inf"), ValueError, "radius must be positive"),
        (np.zeros((5, 2)), "0.1", TypeError, "radius must be a number"),
    ],
)
def test_bad_construction_arguments_raise_clear_errors(points, radius, error, match):
    with pytest.raises(error, match=match):
        gw.Operators(points, radius)


def test_bad_names_and_fields_raise_clear_errors():
    x = lattice(8, 2)
    with pytest.raises(ValueError, match="unknown kernel 'gauss'.*wendland_c2"):
        gw.Operators(x, 0.3, kernel="gauss")
    with pytest.raises(ValueError, match="backend must be"):
        gw.Operators(x, 0.3, backend="opencl")
    ops = gw.Operators(x, 0.3)
    with pytest.raises(ValueError, match="unknown variant 'fancy'"):
        ops.laplacian(np.zeros(len(x)), "fancy")
    with pytest.raises(TypeError, match="dtype float64"):
        ops.gradient(np.zeros(len(x), dtype=np.float32))
    with pytest.raises(ValueError, match=r"shape \(64,\)"):
        ops.gradient(np.zeros(10))
    with pytest.raises(ValueError, match=r"u must have shape \(64, 2\)"):
        ops.divergence(np.zeros((len(x), 3)))
    with pytest.raises(ValueError, match=r"at must have shape"):
        ops.interpolate(np.zeros(len(x)), np.zeros((3, 3)))
    if "cuda" not in gw.backends():
        with pytest.raises(ValueError, match="cuda"):
            gw.Operators(x, 0.3, backend="cuda")
    with pytest.raises(ValueError, match="at least 1"):
        gw.set_num_threads(0)
