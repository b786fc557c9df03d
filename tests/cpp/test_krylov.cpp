// Krylov solvers (appendix D) on assembled matrices with known solutions: convergence to the
// direct answer, breakdown and non-convergence reported as such, deterministic iterates.
#include <gtest/gtest.h>

#include <cmath>

#include "greenwater/krylov.hpp"
#include "greenwater/krylov/amg.hpp"
#include "greenwater/sparse_matrix.hpp"

namespace gw {

namespace {

/// 2D five-point convection-diffusion on an m x m grid with Dirichlet walls folded in:
/// -lap u + c . grad u, upwinded; symmetric (SPD) for c = 0.
CsrMatrix<double> convection_diffusion(int m, double cx, double cy) {
  CsrMatrix<double> a;
  a.rows = m * m;
  const double h = 1.0 / (m + 1);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const Index row = j * m + i;
      auto add = [&](int ii, int jj, double v) {
        if (ii < 0 || jj < 0 || ii >= m || jj >= m) return;
        a.columns.push_back(jj * m + ii);
        a.values.push_back(v);
      };
      add(i, j - 1, -1.0 / (h * h) - cy / h);
      add(i - 1, j, -1.0 / (h * h) - cx / h);
      add(i, j, 4.0 / (h * h) + (cx + cy) / h);
      add(i + 1, j, -1.0 / (h * h));
      add(i, j + 1, -1.0 / (h * h));
      a.offsets.push_back(static_cast<Index>(a.columns.size()));
      (void)row;
    }
  return a;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

class KrylovMethods : public ::testing::TestWithParam<krylov::Method> {};

TEST_P(KrylovMethods, ConvergeToTheExactSolution) {
  const krylov::Method method = GetParam();
  const bool symmetric = method == krylov::Method::cg;
  const CsrMatrix<double> a = convection_diffusion(30, symmetric ? 0.0 : 40.0, symmetric ? 0.0 : 25.0);
  const Index n = a.rows;
  std::vector<double> exact(n), b(n), x(n, 0.0);
  for (Index i = 0; i < n; ++i) exact[i] = std::sin(0.1 * i) + 0.01 * i;
  a.apply(exact.data(), b.data());
  krylov::Control c;
  c.tolerance = 1e-10;
  c.max_iterations = 2000;
  c.restart = 40;
  c.exact = exact.data();
  const krylov::JacobiPreconditioner<double> jacobi(a);
  const krylov::Result r = krylov::solve(method, a, jacobi, b.data(), x.data(), c);
  EXPECT_TRUE(r.converged()) << krylov::status_name(r.status) << " " << r.message;
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_LT(max_diff(x, exact), 1e-6);
  EXPECT_EQ(static_cast<int>(r.residual_history.size()), r.iterations);
  EXPECT_EQ(r.error_history.size(), r.residual_history.size());
  EXPECT_LT(r.error_history.back(), 1e-6);
  EXPECT_GT(r.iterations, 5);

  // warm start from the solution: converged at once
  krylov::Control c2 = c;
  c2.exact = nullptr;
  const krylov::Result again = krylov::solve(method, a, jacobi, b.data(), x.data(), c2);
  EXPECT_TRUE(again.converged());
  EXPECT_LE(again.iterations, 1);

  // an iteration limit is reported as such, never as convergence
  std::vector<double> y(n, 0.0);
  krylov::Control c3 = c2;
  c3.max_iterations = 3;
  const krylov::Result capped = krylov::solve(method, a, jacobi, b.data(), y.data(), c3);
  EXPECT_EQ(capped.status, krylov::Status::max_iterations);
  EXPECT_GT(capped.residual, c3.tolerance);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, KrylovMethods,
                         ::testing::Values(krylov::Method::cg, krylov::Method::bicgstab, krylov::Method::gmres,
                                           krylov::Method::tfqmr, krylov::Method::qmrcgstab),
                         [](const ::testing::TestParamInfo<krylov::Method>& info) { return std::string(method_name(info.param)); });

// Dirichlet rows (identity) with a right-hand side only there: Jacobi-preconditioned Lanczos
// methods break down in the first step (r0 . r = 0) and must restart, not fail.
TEST(Krylov, LanczosBreakdownRestarts) {
  CsrMatrix<double> a = convection_diffusion(12, 5.0, 3.0);
  const Index n = a.rows;
  // make the first and last rows Dirichlet: -u = -g
  for (Index row : {Index(0), n - 1}) {
    for (Index k = a.offsets[row]; k < a.offsets[row + 1]; ++k) a.values[k] = a.columns[k] == row ? -1.0 : 0.0;
  }
  std::vector<double> b(n, 0.0), x(n, 0.0);
  b[0] = -1.0;
  b[n - 1] = -2.0;
  const krylov::JacobiPreconditioner<double> jacobi(a);
  int broke = 0;
  for (auto m : {krylov::Method::bicgstab, krylov::Method::tfqmr, krylov::Method::qmrcgstab}) {
    std::fill(x.begin(), x.end(), 0.0);
    krylov::Control c;
    c.tolerance = 1e-10;
    broke += krylov::solve_once(m, a, jacobi, b.data(), x.data(), c).status == krylov::Status::breakdown;
    std::fill(x.begin(), x.end(), 0.0);
    const krylov::Result r = krylov::solve(m, a, jacobi, b.data(), x.data(), c);
    EXPECT_TRUE(r.converged()) << method_name(m) << ": " << krylov::status_name(r.status) << " " << r.message;
    EXPECT_NEAR(x[0], 1.0, 1e-8);
    EXPECT_NEAR(x[n - 1], 2.0, 1e-8);
  }
  EXPECT_GT(broke, 0);  // the set-up does provoke the breakdown
}

TEST(Krylov, ConjugateGradientsReportIndefiniteOperators) {
  CsrMatrix<double> a;  // diag(1, -1): symmetric indefinite
  a.rows = 2;
  a.offsets = {0, 1, 2};
  a.columns = {0, 1};
  a.values = {1.0, -1.0};
  std::vector<double> b = {1.0, 1.0}, x = {0.0, 0.0};
  const krylov::IdentityPreconditioner<double> id{2};
  const krylov::Result r = krylov::cg(a, id, b.data(), x.data(), krylov::Control{});
  EXPECT_EQ(r.status, krylov::Status::breakdown);
  EXPECT_FALSE(r.message.empty());
}

TEST(Krylov, ZeroRightHandSideGivesZero) {
  const CsrMatrix<double> a = convection_diffusion(5, 0, 0);
  std::vector<double> b(a.rows, 0.0), x(a.rows, 0.0);
  const krylov::IdentityPreconditioner<double> id{a.rows};
  for (auto m : {krylov::Method::cg, krylov::Method::bicgstab, krylov::Method::gmres, krylov::Method::tfqmr,
                 krylov::Method::qmrcgstab}) {
    const krylov::Result r = krylov::solve(m, a, id, b.data(), x.data(), krylov::Control{});
    EXPECT_TRUE(r.converged());
    EXPECT_EQ(r.iterations, 0);
  }
}

TEST(Krylov, SingleVersusDoublePrecision) {
  const CsrMatrix<double> a = convection_diffusion(20, 10.0, 5.0);
  CsrMatrix<float> af;
  af.rows = a.rows;
  af.offsets = a.offsets;
  af.columns = a.columns;
  af.values.assign(a.values.begin(), a.values.end());
  std::vector<float> exact(a.rows), b(a.rows), x(a.rows, 0.0f);
  for (Index i = 0; i < a.rows; ++i) exact[i] = std::cos(0.05f * i);
  af.apply(exact.data(), b.data());
  krylov::Control c;
  c.tolerance = 1e-5;
  const krylov::JacobiPreconditioner<float> jacobi(af);
  const krylov::Result r = krylov::bicgstab(af, jacobi, b.data(), x.data(), c);
  EXPECT_TRUE(r.converged()) << r.message;
  for (Index i = 0; i < a.rows; ++i) EXPECT_NEAR(x[i], exact[i], 1e-3);
}

/// Iterations of QMRCGStab to 1e-8 on the m x m convection-diffusion matrix, with AMG or Jacobi.
int iterations_to_converge(int m, bool amg, double* error, bool smoothed = false) {
  const CsrMatrix<double> a = convection_diffusion(m, 20.0, 10.0);
  const Index n = a.rows;
  std::vector<double> exact(n), b(n), x(n, 0.0);
  for (Index i = 0; i < n; ++i) exact[i] = std::sin(0.05 * i) + std::cos(0.003 * i);
  a.apply(exact.data(), b.data());
  krylov::Control c;
  c.tolerance = 1e-8;
  c.max_iterations = 5000;
  krylov::Result r;
  if (amg) {
    krylov::AmgOptions o;
    o.smoothed_prolongation = smoothed;
    o.coarsest = 150;
    const krylov::AmgPreconditioner<double> m(a, o);
    EXPECT_GT(m.levels(), 2);
    EXPECT_LT(m.operator_complexity(), 2.5);
    r = krylov::solve(krylov::Method::qmrcgstab, a, m, b.data(), x.data(), c);
  } else {
    r = krylov::solve(krylov::Method::qmrcgstab, a, krylov::JacobiPreconditioner<double>(a), b.data(), x.data(), c);
  }
  EXPECT_TRUE(r.converged()) << krylov::status_name(r.status);
  *error = max_diff(x, exact);
  return r.iterations;
}

TEST(Krylov, AlgebraicMultigridIterationsHardlyGrowWithTheGrid) {
  double e = 0;
  const int jacobi128 = iterations_to_converge(128, false, &e);
  EXPECT_LT(e, 1e-6);
  for (bool smoothed : {false, true}) {
    double e1 = 0, e2 = 0;
    const int amg64 = iterations_to_converge(64, true, &e1, smoothed);
    const int amg128 = iterations_to_converge(128, true, &e2, smoothed);
    EXPECT_LT(e1, 1e-6);
    EXPECT_LT(e2, 1e-6);
    // measured: plain 19 and 35, smoothed 7 and 9, Jacobi 230 at 128^2 (about 2x per halving of h)
    EXPECT_LT(amg128, (smoothed ? 1.5 : 2.0) * amg64 + 2);
    EXPECT_GT(jacobi128, 5 * amg128);
  }
}

TEST(Krylov, PlainAggregationsGalerkinProductEqualsTheTwoSparseProducts) {
  // R0 A P0 summed by aggregate (amg_detail::galerkin_plain) is bitwise multiply(R0, multiply(A, P0)),
  // with rows outside every aggregate (agg < 0: no entry in P0) and scattered values
  CsrMatrix<double> a = convection_diffusion(23, 20.0, 10.0);
  for (std::size_t k = 0; k < a.values.size(); ++k) a.values[k] *= 1.0 + 0.37 * std::sin(1.7 * double(k));
  const Index n = a.rows;
  std::vector<Index> agg(static_cast<std::size_t>(n));
  Index count = 0;
  for (Index i = 0; i < n; ++i) agg[i] = i % 17 == 5 ? -1 : (i / 23 / 3) * 8 + (i % 23) / 3;
  for (Index i = 0; i < n; ++i) count = std::max(count, agg[i] + 1);
  CsrMatrix<double> p0;
  p0.rows = n;
  p0.offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Index i = 0; i < n; ++i) {
    if (agg[i] >= 0) {
      p0.columns.push_back(agg[i]);
      p0.values.push_back(1.0);
    }
    p0.offsets[i + 1] = static_cast<Index>(p0.columns.size());
  }
  const CsrMatrix<double> r0 = krylov::amg_detail::transpose(p0, count);
  const CsrMatrix<double> two = krylov::amg_detail::multiply(r0, krylov::amg_detail::multiply(a, p0, count), count);
  const CsrMatrix<double> one = krylov::amg_detail::galerkin_plain(a, r0, agg, count);
  ASSERT_EQ(one.rows, two.rows);
  ASSERT_EQ(one.offsets, two.offsets);
  ASSERT_EQ(one.columns, two.columns);
  for (std::size_t k = 0; k < one.values.size(); ++k) ASSERT_EQ(one.values[k], two.values[k]) << k;
}

TEST(Krylov, AlgebraicMultigridSolvesSmallSystemsDirectly) {
  const CsrMatrix<double> a = convection_diffusion(10, 5.0, 0.0);
  const krylov::AmgPreconditioner<double> m(a);
  EXPECT_EQ(m.levels(), 1);  // 100 rows: below the coarsest size, one dense LU
  std::vector<double> exact(a.rows), b(a.rows), x(a.rows);
  for (Index i = 0; i < a.rows; ++i) exact[i] = 1.0 + i;
  a.apply(exact.data(), b.data());
  m.apply(b.data(), x.data());
  EXPECT_LT(max_diff(x, exact), 1e-9);
}

TEST(Krylov, AlgebraicMultigridInSinglePrecision) {
  const CsrMatrix<double> ad = convection_diffusion(64, 20.0, 10.0);
  CsrMatrix<float> a;
  a.rows = ad.rows;
  a.offsets = ad.offsets;
  a.columns = ad.columns;
  a.values.assign(ad.values.begin(), ad.values.end());
  std::vector<float> exact(a.rows), b(a.rows), x(a.rows, 0.0f);
  for (Index i = 0; i < a.rows; ++i) exact[i] = float(std::sin(0.05 * i) + 1.0);
  a.apply(exact.data(), b.data());
  krylov::Control c;
  c.tolerance = 1e-5;
  c.max_iterations = 500;
  const krylov::AmgPreconditioner<float> m(a);
  const krylov::Result r = krylov::solve(krylov::Method::qmrcgstab, a, m, b.data(), x.data(), c);
  EXPECT_TRUE(r.converged()) << krylov::status_name(r.status);
  EXPECT_LT(r.iterations, 40);
  double e = 0;
  for (Index i = 0; i < a.rows; ++i) e = std::max(e, double(std::abs(x[i] - exact[i])));
  EXPECT_LT(e, 1e-3);
}

}  // namespace gw
