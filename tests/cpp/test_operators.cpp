// WLS operators (§3.1-3.3) against exact answers: linear fields exactly (gradient,
// divergence, curl, interpolation) on regular and scattered clouds, quadratic fields exactly
// for every Laplacian on regular grids; ill-conditioned neighbourhoods flagged, never NaN.
#include <cmath>

#include "greenwater/operators.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/small_tensor.hpp"
#include "test_support.hpp"

namespace gw {

template <class C>
class OperatorsTest : public ::testing::Test {};
TYPED_TEST_SUITE(OperatorsTest, test::AllConfigs);

namespace {

template <int D, class R>
std::vector<Vec<D, R>> cloud(double c) {
  return test::lattice<D, R>(D == 2 ? 24 : 12, 1.0 / (D == 2 ? 24 : 12), c, 5);
}

/// Points whose compact sphere lies inside the cloud's box (one-sided stencils excluded).
template <int D, class R>
bool interior(const Vec<D, R>& p, double lo, double hi, double h) {
  for (int a = 0; a < D; ++a)
    if (p[a] < lo + h || p[a] > hi - h) return false;
  return true;
}

}  // namespace

TYPED_TEST(OperatorsTest, GradientDivergenceCurlExactForLinearFields) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  for (double c : {0.0, 0.6}) {
    const auto x = cloud<D, R>(c);
    const R h = R(2.7 / (D == 2 ? 24 : 12));
    auto ops = make_operators<D, R>(x, h, Weighting::wendland_c2);
    const Index n = ops->size();
    Vec<D, R> a;
    for (int k = 0; k < D; ++k) a[k] = R(0.3 + 0.7 * k);
    Mat<D, R> A;
    for (int r = 0; r < D; ++r)
      for (int k = 0; k < D; ++k) A(r, k) = R(0.25 * (r + 1) - 0.5 * k + (r == k ? 1.0 : 0.0));
    std::vector<R> f(n);
    std::vector<Vec<D, R>> u(n);
    for (Index i = 0; i < n; ++i) {
      f[i] = R(2) + a.dot(x[i]);
      u[i] = A * x[i];
    }
    std::vector<Vec<D, R>> g(n);
    ops->gradient(Weighting::wendland_c2, {f.data(), n, 1}, g.data());
    std::vector<R> div(n);
    ops->divergence(Weighting::wendland_c2, u.data(), div.data());
    std::vector<Curl<D, R>> curl(n);
    ops->curl(Weighting::wendland_c2, u.data(), curl.data());
    std::vector<Mat<D, R>> jac(n);
    ops->jacobian(Weighting::wendland_c2, u.data(), jac.data());
    const double tol = test::exact_tol<R>() * 10;
    for (Index i = 0; i < n; ++i) {  // exact everywhere, boundary points included
      ASSERT_LT((g[i] - a).norm(), tol * a.norm()) << "c=" << c << " point " << i;
      ASSERT_LT((jac[i] - A).norm(), tol * A.norm()) << "point " << i;
      ASSERT_NEAR(div[i], A.trace(), tol * A.norm());
      if constexpr (D == 2) {
        ASSERT_NEAR(curl[i], A(1, 0) - A(0, 1), tol * A.norm());
      } else {
        const Vec<3, R> w(A(2, 1) - A(1, 2), A(0, 2) - A(2, 0), A(1, 0) - A(0, 1));
        ASSERT_LT((curl[i] - w).norm(), tol * A.norm());
      }
    }
  }
}

TYPED_TEST(OperatorsTest, EveryLaplacianExactForQuadraticsOnRegularGrids) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const int m = D == 2 ? 24 : 12;
  const double dx = 1.0 / m;
  const auto x = test::lattice<D, R>(m, dx);
  // f = sum_a c_a x_a^2 + mixed terms + linear: exact Laplacian 2 sum_a c_a
  for (double hr : {1.5, 2.5}) {
    const R h = R(hr * dx);
    auto ops = make_operators<D, R>(x, h, Weighting::wendland_c2);
    const Index n = ops->size();
    std::vector<R> f(n), out(n);
    std::vector<std::uint8_t> q(n);
    double exact = 0;
    for (int a = 0; a < D; ++a) exact += 2 * (1.0 + a);
    for (Index i = 0; i < n; ++i) {
      double v = 0.5;
      for (int a = 0; a < D; ++a) v += (1.0 + a) * x[i][a] * x[i][a] + 0.3 * x[i][a];
      v += 0.7 * x[i][0] * x[i][1];
      f[i] = R(v);
    }
    for (auto variant : {LaplacianVariant::naive, LaplacianVariant::sum, LaplacianVariant::basic_inverse,
                         LaplacianVariant::full_inverse}) {
      ops->laplacian(variant, default_weighting(variant), {f.data(), n, 1}, {out.data(), n, 1}, q.data());
      const double tol = test::exact_tol<R>() * (sizeof(R) == 4 ? 50 : 1e3);
      int checked = 0;
      for (Index i = 0; i < n; ++i) {
        if (!interior<D, R>(x[i], 0.0, 1.0 - dx, h)) continue;
        ++checked;
        ASSERT_EQ(q[i], stencil_ok);
        ASSERT_NEAR(out[i], exact, tol * exact) << laplacian_name(variant) << " h=" << hr << " point " << i;
      }
      EXPECT_GT(checked, 20);
    }
  }
}

TYPED_TEST(OperatorsTest, VectorSumLaplacianEqualsTheSumLaplacianOfEachComponent) {
  // The flow solver's viscous term takes all components in one pass (SumVectorLaplacianKernel):
  // the same values and flags as (3.36) per component, on a scattered cloud with its edges.
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const auto x = cloud<D, R>(0.8);
  const R h = R(2.4 / (D == 2 ? 24 : 12));
  auto ops = make_operators<D, R>(x, h, Weighting::spiked);
  const Index n = ops->size();
  std::vector<Vec<D, R>> u(n), fused(n);
  for (Index i = 0; i < n; ++i)
    for (int a = 0; a < D; ++a) u[i][a] = R(std::sin(3.0 * x[i][0] + a) * std::cos(2.0 * x[i][D - 1] - a));
  std::vector<std::uint8_t> qf(n), q(n);
  const LaplacianWeighting lw = default_weighting(LaplacianVariant::sum);
  parallel_for(backend::OpenMP{}, n,
               SumVectorLaplacianKernel<D, R, weighting::Spiked>{ops->positions().data(), view(ops->neighbours()),
                                                                 R(1) / ops->radius(), u.data(), fused.data(), qf.data()});
  ASSERT_EQ(lw.laplacian, Weighting::spiked);
  std::vector<R> component(n), lap(n);
  for (int a = 0; a < D; ++a) {
    for (Index i = 0; i < n; ++i) component[i] = u[i][a];
    ops->laplacian(LaplacianVariant::sum, lw, {component.data(), n, 1}, {lap.data(), n, 1}, q.data());
    for (Index i = 0; i < n; ++i) {
      ASSERT_EQ(qf[i], q[i]) << i;
      ASSERT_NEAR(fused[i][a], lap[i], (sizeof(R) == 4 ? 1e-3 : 1e-9) * (1 + std::abs(lap[i]))) << "point " << i << " component " << a;
    }
  }
}

TYPED_TEST(OperatorsTest, CachedPairWeightsGiveBitwiseTheSameOperators) {
  // The stencil pass stores W(r_ij / h) per list entry (renormalisation.hpp); the gradient,
  // Jacobian and sum Laplacians read it instead of evaluating (5.6) again: the same bits.
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  using K = weighting::Spiked;
  const auto x = cloud<D, R>(0.8);
  const R h = R(2.4 / (D == 2 ? 24 : 12));
  auto ops = make_operators<D, R>(x, h, Weighting::spiked);
  const Index n = ops->size();
  const NeighbourView nb = view(ops->neighbours());
  const R inv_h = R(1) / ops->radius();
  std::vector<Mat<D, R>> b(n);
  std::vector<Vec<D, R>> o(n), bo(n);
  std::vector<R> inv_omega(n), weight(static_cast<std::size_t>(ops->neighbours().offsets.back()), R(-1));
  std::vector<std::uint8_t> quality(n);
  const StencilView<D, R> out{b.data(), o.data(), bo.data(), inv_omega.data(), quality.data(), weight.data()};
  parallel_for(backend::OpenMP{}, n, RenormaliseKernel<D, R, K>{x.data(), nb, inv_h, out});
  ConstStencilView<D, R> cached = as_const(out), evaluated = as_const(out);
  evaluated.weight = nullptr;
  for (R w : weight) ASSERT_GE(w, R(0));  // every entry written
  std::vector<R> f(n);
  std::vector<Vec<D, R>> u(n);
  for (Index i = 0; i < n; ++i) {
    f[i] = R(std::sin(3.0 * x[i][0]) * std::cos(2.0 * x[i][D - 1]));
    for (int a = 0; a < D; ++a) u[i][a] = R(std::cos(2.0 * x[i][0] + a) * std::sin(x[i][D - 1] - a));
  }
  std::vector<Vec<D, R>> g1(n), g2(n), l1(n), l2(n);
  std::vector<Mat<D, R>> j1(n), j2(n);
  std::vector<R> s1(n), s2(n);
  std::vector<std::uint8_t> q1(n), q2(n);
  const StridedSpan<const R> fs{f.data(), n, 1};
  parallel_for(backend::OpenMP{}, n, GradientKernel<D, R, K>{x.data(), nb, inv_h, cached, fs, g1.data()});
  parallel_for(backend::OpenMP{}, n, GradientKernel<D, R, K>{x.data(), nb, inv_h, evaluated, fs, g2.data()});
  parallel_for(backend::OpenMP{}, n, JacobianKernel<D, R, K>{x.data(), nb, inv_h, cached, u.data(), j1.data()});
  parallel_for(backend::OpenMP{}, n, JacobianKernel<D, R, K>{x.data(), nb, inv_h, evaluated, u.data(), j2.data()});
  parallel_for(backend::OpenMP{}, n,
               SumVectorLaplacianKernel<D, R, K>{x.data(), nb, inv_h, u.data(), l1.data(), q1.data(), weight.data()});
  parallel_for(backend::OpenMP{}, n, SumVectorLaplacianKernel<D, R, K>{x.data(), nb, inv_h, u.data(), l2.data(), q2.data()});
  const StridedSpan<R> s1v{s1.data(), n, 1}, s2v{s2.data(), n, 1};
  parallel_for(backend::OpenMP{}, n, SumLaplacianKernel<D, R, K>{x.data(), nb, inv_h, fs, s1v, q1.data(), weight.data()});
  parallel_for(backend::OpenMP{}, n, SumLaplacianKernel<D, R, K>{x.data(), nb, inv_h, fs, s2v, q2.data()});
  for (Index i = 0; i < n; ++i) {
    for (int a = 0; a < D; ++a) {
      ASSERT_EQ(g1[i][a], g2[i][a]) << i;
      ASSERT_EQ(l1[i][a], l2[i][a]) << i;
      for (int c = 0; c < D; ++c) ASSERT_EQ(j1[i](a, c), j2[i](a, c)) << i;
    }
    ASSERT_EQ(s1[i], s2[i]) << i;
  }
}

// The SPH (Brookshaw) baseline is only consistent up to its quadrature error: zero for linear
// fields on a regular grid (by symmetry), and a quadratic's Laplacian improves as h / dx grows.
TYPED_TEST(OperatorsTest, SphLaplacianBaselineOnRegularGrids) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const int m = D == 2 ? 30 : 14;
  const double dx = 1.0 / m;
  const auto x = test::lattice<D, R>(m, dx);
  double previous_error = 1e30;  // (interior: neighbours' volumes complete, 2h from the edge)
  for (double hr : {1.5, 2.5, 3.5}) {
    const R h = R(hr * dx);
    auto ops = make_operators<D, R>(x, h, Weighting::wendland_c2);
    const Index n = ops->size();
    std::vector<R> lin(n), quad(n), out(n);
    std::vector<std::uint8_t> q(n);
    for (Index i = 0; i < n; ++i) {
      lin[i] = R(1) + R(0.5) * x[i][0] - x[i][1];
      quad[i] = x[i].squaredNorm();
    }
    const LaplacianWeighting w = default_weighting(LaplacianVariant::sph);
    ops->laplacian(LaplacianVariant::sph, w, {lin.data(), n, 1}, {out.data(), n, 1}, q.data());
    double worst = 0;
    for (Index i = 0; i < n; ++i)
      if (interior<D, R>(x[i], 0.0, 1.0 - dx, 2 * h)) worst = std::max(worst, std::abs(double(out[i])));
    EXPECT_LT(worst, sizeof(R) == 4 ? 1e-2 : 1e-9) << "h=" << hr;
    ops->laplacian(LaplacianVariant::sph, w, {quad.data(), n, 1}, {out.data(), n, 1}, q.data());
    double err = 0;
    for (Index i = 0; i < n; ++i)
      if (interior<D, R>(x[i], 0.0, 1.0 - dx, 2 * h)) err = std::max(err, std::abs(double(out[i]) / (2.0 * D) - 1.0));
    EXPECT_LT(err, previous_error) << "h=" << hr;
    previous_error = err;
  }
  EXPECT_LT(previous_error, 0.1);
}

TYPED_TEST(OperatorsTest, InterpolationReproducesConstantsAndFlagsEmptyLocations) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const auto x = cloud<D, R>(0.5);
  const R h = R(2.0 / (D == 2 ? 24 : 12));
  auto ops = make_operators<D, R>(x, h, Weighting::wendland_c2);
  const Index n = ops->size();
  std::vector<R> f(n, R(3.25));
  std::vector<Vec<D, R>> at = {Vec<D, R>::Constant(R(0.5)), Vec<D, R>::Constant(R(5.0))};
  std::vector<R> out(2);
  std::vector<std::uint8_t> q(2);
  ops->interpolate(Weighting::wendland_c2, {f.data(), n, 1}, {at.data(), 2}, {out.data(), 2, 1}, q.data());
  EXPECT_NEAR(out[0], 3.25, 1e-5);
  EXPECT_EQ(q[0], stencil_ok);
  EXPECT_TRUE(std::isnan(out[1]));
  EXPECT_EQ(q[1], stencil_isolated);
}

TYPED_TEST(OperatorsTest, IllConditionedNeighbourhoodsAreFlaggedAndFinite) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  // points on a line (collinear in 2D and 3D) plus one isolated point
  std::vector<Vec<D, R>> x;
  for (int k = 0; k < 20; ++k) {
    Vec<D, R> p = Vec<D, R>::Zero();
    p[0] = R(0.1 * k);
    p[1] = R(0.05 * k);
    x.push_back(p);
  }
  x.push_back(Vec<D, R>::Constant(R(10)));
  auto ops = make_operators<D, R>(x, R(0.35), Weighting::wendland_c2);
  const Index n = ops->size();
  std::vector<std::uint8_t> q(n);
  std::vector<Mat<D, R>> b(n);
  ops->renormalisation(Weighting::wendland_c2, b.data(), nullptr, nullptr, nullptr, q.data());
  for (Index i = 0; i < n - 1; ++i) {
    EXPECT_EQ(q[i], stencil_ill_conditioned) << i;
    EXPECT_TRUE(b[i].allFinite());
  }
  EXPECT_EQ(q[n - 1], stencil_isolated);
  // the gradient along the line is still right: f = x + 2y grows at 0.2 per unit step 0.1118
  std::vector<R> f(n);
  for (Index i = 0; i < n; ++i) f[i] = x[i][0] + 2 * x[i][1];
  std::vector<Vec<D, R>> g(n);
  ops->gradient(Weighting::wendland_c2, {f.data(), n, 1}, g.data());
  Vec<D, R> dir = x[1] - x[0];
  dir.normalize();
  for (Index i = 0; i < n; ++i) {
    ASSERT_TRUE(g[i].allFinite());
    if (i < n - 1) EXPECT_NEAR(g[i].dot(dir), (R(1) * dir[0] + R(2) * dir[1]), 1e-3);
  }
  EXPECT_EQ(g[n - 1].norm(), R(0));
  for (int v = 0; v < static_cast<int>(LaplacianVariant::count); ++v) {
    const auto variant = static_cast<LaplacianVariant>(v);
    std::vector<R> out(n);
    std::vector<std::uint8_t> lq(n);
    ops->laplacian(variant, default_weighting(variant), {f.data(), n, 1}, {out.data(), n, 1}, lq.data());
    for (Index i = 0; i < n; ++i) ASSERT_TRUE(std::isfinite(out[i])) << laplacian_name(variant) << " " << i;
    EXPECT_NE(lq[n - 1], stencil_ok) << laplacian_name(variant);
  }
}

TYPED_TEST(OperatorsTest, NeighbourhoodVolumeCountsInteriorNeighbours) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const int m = D == 2 ? 24 : 12;
  const double dx = 1.0 / m;
  const auto x = test::lattice<D, R>(m, dx);
  const R h = R(2.8 * dx);
  auto ops = make_operators<D, R>(x, h, Weighting::wendland_c2);
  std::vector<R> v(ops->size());
  ops->neighbourhood_volume(Weighting::wendland_c2, v.data());
  const double vd = 3.14159265358979 * (D + 1) / 3.0 * std::pow(2.8, D);  // (3.48)
  for (Index i = 0; i < ops->size(); ++i) {
    if (interior<D, R>(x[i], 0.0, 1.0 - dx, h)) {
      EXPECT_NEAR(v[i], ops->neighbours().count(i), 1e-3);  // o_i = 0: V~ = number of neighbours
      EXPECT_NEAR(v[i] / vd, 1.0, 0.25);  // V_d (3.48) is the continuous count; the lattice has 20 in 2D
    }
  }
  // a corner point has a small volume: detected as an edge point by (3.47) with lambda_FS = 0.3
  EXPECT_LT(v[0], 0.3 * vd);
}

TYPED_TEST(OperatorsTest, RejectsBadInput) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  auto x = cloud<D, R>(0.0);
  EXPECT_THROW((make_operators<D, R>(x, R(0), Weighting::wendland_c2)), std::invalid_argument);
  EXPECT_THROW((make_operators<D, R>(x, R(-1), Weighting::wendland_c2)), std::invalid_argument);
  EXPECT_THROW((make_operators<D, R>(x, R(0.1), Weighting::wendland_c2, "opencl")), std::invalid_argument);
  x[3][0] = std::numeric_limits<R>::quiet_NaN();
  EXPECT_THROW((make_operators<D, R>(x, R(0.1), Weighting::wendland_c2)), std::invalid_argument);
}

}  // namespace gw
