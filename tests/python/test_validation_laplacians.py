"""Full-resolution validation of the §5.1.1 Laplacian study (``pytest -m validation``; a few
minutes). The default suite checks the same properties on the quick subset."""

import pytest

from greenwater.studies import laplacian_convergence as study

pytestmark = pytest.mark.validation

WLS = ("naive", "sum", "basic_inverse", "full_inverse")


@pytest.fixture(scope="module")
def series():
    return [study.run_series(spec, seeds=3) for spec in study.series_specs(quick=False)]


def test_second_order_on_regular_grids_in_2d_and_3d(series):
    regular = [s for s in series if s.scatter == 0.0]
    assert {s.dim for s in regular} == {2, 3}
    for s in regular:
        for v in WLS:
            # the finest three levels: the asymptotic rate of figure 5.1
            assert s.slopes[v]["fine"] == pytest.approx(2.0, abs=0.2), (s.dim, s.factor, v)


def test_scattered_clouds_converge_then_level_off_and_sph_diverges(series):
    scattered = [s for s in series if s.scatter > 0.0]
    for s in scattered:
        for v in WLS:
            # figures 5.4-5.6: converging on the coarse levels (at least first order) ...
            assert s.slopes[v]["coarse"] > 0.9, (s.dim, s.scatter, s.factor, v)
            # ... and never growing under refinement by more than the seed-to-seed scatter
            assert s.errors[v][-1] < 1.2 * min(s.errors[v]), (s.dim, s.scatter, s.factor, v)
        if s.dim == 2:
            assert s.slopes["sph"]["fine"] < -0.3, (s.scatter, s.factor)  # the SPH Laplacian diverges
