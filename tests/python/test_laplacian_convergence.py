"""The §5.1.1 Laplacian study: test functions, cloud generation, and the convergence
properties the thesis reports, on the quick (coarse, 2D) subset of the study."""

from __future__ import annotations

import json

import numpy as np
import pytest

from greenwater.studies import laplacian_convergence as study
from greenwater.studies.test_functions import FRANKE_2D, FRANKE_3D, franke

WLS = ("naive", "sum", "basic_inverse", "full_inverse")  # the thesis's Laplacians, without SPH


# ---- test functions ------------------------------------------------------------------------------
def test_franke_2d_is_equation_5_1():
    x, y = np.random.default_rng(1).random((2, 50))
    expected = (
        0.75 * np.exp(-((9 * x - 2) ** 2) / 4 - (9 * y - 2) ** 2 / 4)
        + 0.75 * np.exp(-((9 * x + 1) ** 2) / 49 - (9 * y + 1) / 10)
        + 0.5 * np.exp(-((9 * x - 7) ** 2) / 4 - (9 * y - 3) ** 2 / 4)
        - 0.2 * np.exp(-((9 * x - 4) ** 2) - (9 * y - 7) ** 2)
    )
    np.testing.assert_allclose(FRANKE_2D(np.column_stack([x, y])), expected, rtol=1e-14)


def test_franke_3d_is_the_trivariate_franke_function():
    x, y, z = np.random.default_rng(2).random((3, 50))
    expected = (
        0.75 * np.exp(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2 + (9 * z - 2) ** 2) / 4)
        + 0.75 * np.exp(-((9 * x + 1) ** 2) / 49 - (9 * y + 1) / 10 - (9 * z + 1) / 10)
        + 0.5 * np.exp(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2 + (9 * z - 5) ** 2) / 4)
        - 0.2 * np.exp(-((9 * x - 4) ** 2) - (9 * y - 7) ** 2 - (9 * z - 5) ** 2)
    )
    np.testing.assert_allclose(FRANKE_3D(np.column_stack([x, y, z])), expected, rtol=1e-14)


@pytest.mark.parametrize("dim", [2, 3])
def test_exact_laplacian_matches_finite_differences(dim):
    test = franke(dim)
    x = np.random.default_rng(3).uniform(-0.1, 1.1, (200, dim))
    step = 1e-4
    # Central differences: truncation (step^2 f'''' / 12) and round-off (eps f / step^2) both stay
    # below 1e-6 of the Laplacian's scale here, while a wrong term of the exact Laplacian is O(1).
    fd = sum(
        (test(x + step * e) - 2.0 * test(x) + test(x - step * e)) / step**2 for e in np.eye(dim)
    )
    scale = np.abs(test.laplacian(x)).max()
    np.testing.assert_allclose(test.laplacian(x), fd, atol=1e-5 * scale)


def test_franke_rejects_the_wrong_dimension():
    with pytest.raises(ValueError, match="shape"):
        FRANKE_2D(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="dim"):
        franke(1)


# ---- clouds, errors, slopes ------------------------------------------------------------------------
def test_lattice_and_scatter_rule():
    delta, c = 0.05, 0.6
    grid = study.lattice(2, delta)
    assert grid.shape == (21 * 21, 2)
    assert grid.min() == 0.0 and grid.max() == 1.0
    cloud = study.scattered_cloud(2, delta, c, seed=0)
    shift = cloud - grid
    # Each component of the shift e_i c Δ / 2 lies in [-c Δ / 2, c Δ / 2] and fills it.
    assert np.abs(shift).max() <= c * delta / 2
    assert np.abs(shift).max() > 0.9 * c * delta / 2
    np.testing.assert_array_equal(cloud, study.scattered_cloud(2, delta, c, seed=0))
    assert not np.array_equal(cloud, study.scattered_cloud(2, delta, c, seed=1))
    np.testing.assert_array_equal(study.scattered_cloud(2, delta, 0.0, seed=3), grid)
    with pytest.raises(ValueError, match="integer"):
        study.lattice(2, 0.03)


def test_interior_keeps_points_at_least_h_from_the_boundary():
    points = np.array([[0.5, 0.5], [0.2, 0.5], [0.5, 0.81], [0.19, 0.19]])
    np.testing.assert_array_equal(study.interior(points, 0.2), [True, True, False, False])


def test_relative_error_and_fitted_slope():
    assert study.relative_error(np.array([3.0, 4.0]) * 1.1, np.array([3.0, 4.0])) == pytest.approx(0.1)
    deltas = [0.1, 0.05, 0.025, 0.0125]
    errors = [3.0 * d**1.7 for d in deltas]
    slopes = study.observed_slopes(deltas, errors)
    assert slopes == pytest.approx({"all": 1.7, "coarse": 1.7, "fine": 1.7})


# ---- the quick study -------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def quick_series():
    """The quick subset: 2D, Δ = 0.1 ... 0.0125, c = 0 (h = 1.5, 2.5 Δ) and 60 % (h = 2.2, 2.7, 3.5 Δ), seed 0."""
    return {(s.scatter, s.factor): study.run_series(s, seeds=1) for s in study.series_specs(quick=True)}


@pytest.mark.parametrize("factor", [1.5, 2.5])
@pytest.mark.parametrize("variant", WLS)
def test_regular_grid_is_second_order(quick_series, variant, factor):
    # Figure 5.1: second order on regular grids. Measured fine slopes (Δ = 0.05 ... 0.0125):
    # 1.96 (h = 1.5Δ), 1.90-1.91 (h = 2.5Δ); the coarsest level is still pre-asymptotic for
    # h = 2.5Δ (slope 1.6 over 0.1 ... 0.025), which is why the order is read on the finer three.
    slope = quick_series[0.0, factor].slopes[variant]["fine"]
    assert slope == pytest.approx(2.0, abs=0.3)


@pytest.mark.parametrize("factor", [1.5, 2.5])
def test_inverse_versions_coincide_on_regular_grids(quick_series, factor):
    # On a symmetric stencil the third moments C_i vanish, so q_ij = s_ij in (3.38) and the
    # full inversion (3.40) reduces to the basic one (3.44) at every interior point.
    res = quick_series[0.0, factor]
    np.testing.assert_allclose(res.errors["full_inverse"], res.errors["basic_inverse"], rtol=1e-6)


@pytest.mark.parametrize("factor", [2.2, 2.7, 3.5])
@pytest.mark.parametrize("variant", WLS)
def test_scattered_cloud_converges_on_coarse_levels(quick_series, variant, factor):
    # Figure 5.5 (c = 60 %): roughly first-order convergence before the error levels off.
    # Coarse slopes (Δ = 0.1 ... 0.025) over seeds 0-19 range from 0.81 (sum, h = 2.2Δ, just
    # below r_min (5.4) = 2.26Δ) to 1.69; seed 0 gives 0.86-1.65. A Laplacian that stopped
    # converging would have a slope near 0.
    res = quick_series[0.6, factor]
    errors = res.errors[variant][: study.SLOPE_LEVELS]
    assert errors[0] > errors[1] > errors[2]
    assert res.slopes[variant]["coarse"] > 0.8


@pytest.mark.parametrize("factor", [2.2, 2.7, 3.5])
def test_sph_laplacian_diverges_on_scattered_cloud(quick_series, factor):
    # §5.1.1.2: Brookshaw's SPH Laplacian does not converge on scattered points at fixed h/Δ;
    # its error grows roughly like 1/Δ. Over seeds 0-19 the fine slopes (Δ = 0.05 ... 0.0125)
    # lie in [-1.2, -0.75] and the slopes over all levels in [-1.07, -0.06].
    slopes = quick_series[0.6, factor].slopes["sph"]
    assert slopes["fine"] < -0.5
    assert slopes["all"] < 0.5


def test_quick_study_writes_charts_and_summary(tmp_path, capsys):
    assert study.main(["--quick", "--output", str(tmp_path), "--repeats", "1"]) == 0
    for name in ("convergence_2d_c00.png", "convergence_2d_c60.png", "cost_2d_c60.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert len(summary["series"]) == 5
    assert {r["variant"] for r in summary["cost"]["rows"]} == set(study.VARIANTS)
    reference = [r for r in summary["cost"]["rows"] if r["variant"] == "naive" and r["factor"] == 2.0]
    assert reference[0]["relative_cost"] == 1.0
    assert "slope: all coarse  fine" in capsys.readouterr().out
