// The boundary-value-problem operator (§3.6.1-3.6.2): matrix-free rows equal the assembled
// ones; M-matrix properties of the positive sum stencil; exact solutions of quadratic
// problems on regular grids (Dirichlet, Neumann with the Taylor correction and the linear
// extrapolation); error decreasing under refinement on scattered clouds; singular systems found.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "greenwater/krylov.hpp"
#include "greenwater/poisson.hpp"
#include "test_support.hpp"

namespace gw {

namespace {

/// Unit-square lattice of m x m points; the outer ring is the boundary (on the square's edges),
/// interior points scattered by c. Left edge: `left` condition with parent = the next column.
struct SquareProblem {
  std::vector<Vec<2, double>> x;
  PoissonBoundary<2, double> bc;
};

SquareProblem square(int m, double c, BoundaryCondition left, unsigned seed = 3) {
  SquareProblem p;
  const double dx = 1.0 / (m - 1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const bool edge = i == 0 || j == 0 || i == m - 1 || j == m - 1;
      Vec<2, double> pt(i * dx, j * dx);
      if (!edge && !(i == 1 && left != BoundaryCondition::dirichlet)) pt += Vec<2, double>(u(rng), u(rng)) * (c * dx / 2);
      p.x.push_back(pt);
      BoundaryCondition k = edge ? BoundaryCondition::dirichlet : BoundaryCondition::interior;
      Index parent = -1;
      Vec<2, double> n = Vec<2, double>::Zero();
      if (i == 0 && j > 0 && j < m - 1 && left != BoundaryCondition::dirichlet) {
        k = left;
        parent = j * m + 1;
        n = Vec<2, double>(-1.0, 0.0);
      }
      p.bc.kind.push_back(k);
      p.bc.parent.push_back(parent);
      p.bc.normal.push_back(n);
    }
  return p;
}

krylov::Result solve(const PoissonOperator<2, double>& a, std::vector<double>& u, const std::vector<double>& values) {
  std::vector<double> b(values.size());
  a.right_hand_side(values.data(), b.data());
  krylov::Control c;
  c.tolerance = 1e-12;
  c.max_iterations = 5000;
  const krylov::JacobiPreconditioner<double> jacobi(a);
  return krylov::bicgstab(a, jacobi, b.data(), u.data(), c);
}

double relative_error(const std::vector<double>& u, const std::vector<double>& exact) {
  double e = 0, s = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    e += (u[i] - exact[i]) * (u[i] - exact[i]);
    s += exact[i] * exact[i];
  }
  return std::sqrt(e / s);
}

}  // namespace

TEST(Poisson, MatrixFreeAndStoredRowsEqualAssembledRows) {
  for (auto storage : {PoissonStorage::matrix_free, PoissonStorage::stored})
  for (auto form : {NeumannForm::taylor, NeumannForm::linear_extrapolation}) {
    SquareProblem p = square(20, 0.6, BoundaryCondition::robin);
    p.bc.alpha.assign(p.x.size(), 0.7);
    p.bc.pull.assign(p.x.size(), 0.0);
    p.bc.pull_value.assign(p.x.size(), 0.0);
    for (std::size_t i = 0; i < p.x.size(); i += 7) p.bc.pull[i] = 0.2 * double(i % 5);  // soft-surface rows
    auto ops = make_operators<2, double>(p.x, 2.7 / 19, Weighting::wendland_c2);
    PoissonCoefficients<2, double> coef;
    for (const auto& pt : p.x) coef.beta.push_back(2.0 + std::sin(pt[0] * pt[1]));
    coef.reaction.assign(p.x.size(), 0.3);
    PoissonOptions opt;
    opt.neumann = form;
    opt.storage = storage;
    const PoissonOperator<2, double> a(*ops, p.bc, coef, opt);
    ASSERT_EQ(a.matrix_free(), storage == PoissonStorage::matrix_free);
    const CsrMatrix<double> m = a.assemble();
    for (Index i = 0; i < m.rows; ++i) {  // each column once per row (duplicates merged)
      std::vector<Index> cols(m.columns.begin() + m.offsets[i], m.columns.begin() + m.offsets[i + 1]);
      std::sort(cols.begin(), cols.end());
      ASSERT_TRUE(std::adjacent_find(cols.begin(), cols.end()) == cols.end()) << i;
    }
    std::vector<double> u(p.x.size()), y1(p.x.size()), y2(p.x.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::cos(3.0 * p.x[i][0]) + p.x[i][1];
    a.apply(u.data(), y1.data());
    m.apply(u.data(), y2.data());
    for (std::size_t i = 0; i < u.size(); ++i) ASSERT_NEAR(y1[i], y2[i], 1e-12 * (1 + std::abs(y2[i]))) << i;
    std::vector<double> d(u.size()), dm(u.size());
    a.diagonal(d.data());
    m.diagonal(dm.data());
    for (std::size_t i = 0; i < u.size(); ++i) ASSERT_NEAR(d[i], dm[i], 1e-12);
  }
}

TEST(Poisson, PositiveSumStencilGivesAnMMatrix) {
  SquareProblem p = square(24, 0.9, BoundaryCondition::neumann);
  auto ops = make_operators<2, double>(p.x, 3.5 / 23, Weighting::wendland_c2);
  const PoissonOperator<2, double> a(*ops, p.bc, {}, PoissonOptions{});
  const CsrMatrix<double> m = a.assemble();
  for (Index i = 0; i < m.rows; ++i) {
    double diag = 0, off = 0;
    for (Index k = m.offsets[i]; k < m.offsets[i + 1]; ++k) {
      if (m.columns[k] == i) {
        diag += m.values[k];
      } else {
        ASSERT_GE(m.values[k], 0.0) << "row " << i;  // sign pattern of the (negated) L-matrix
        off += m.values[k];
      }
    }
    ASSERT_LT(diag, 0.0);
    ASSERT_GE(std::abs(diag), off * (1 - 1e-12)) << "row " << i;  // weak diagonal dominance (3.61)-(3.63)
  }
  EXPECT_TRUE(a.unconstrained_clumps().empty());  // every point reaches a Dirichlet point
  // without the clamp the same cloud has negative off-diagonal entries
  PoissonOptions raw;
  raw.positive_stencil = PositiveStencil::none;
  const CsrMatrix<double> mr = PoissonOperator<2, double>(*ops, p.bc, {}, raw).assemble();
  int negative = 0;
  for (Index i = 0; i < mr.rows; ++i)
    for (Index k = mr.offsets[i]; k < mr.offsets[i + 1]; ++k) negative += mr.columns[k] != i && mr.values[k] < 0;
  EXPECT_GT(negative, 0);
}

TEST(Poisson, SingularSystemsAreDetected) {
  SquareProblem p = square(12, 0.3, BoundaryCondition::neumann);
  // turn every Dirichlet point into a Neumann one: no point fixes the level of u
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.bc.kind[i] == BoundaryCondition::dirichlet) p.bc.kind[i] = BoundaryCondition::interior;
  auto ops = make_operators<2, double>(p.x, 2.7 / 11, Weighting::wendland_c2);
  const PoissonOperator<2, double> a(*ops, p.bc, {}, PoissonOptions{});
  EXPECT_EQ(a.unconstrained_clumps().size(), 1u);
}

TEST(Poisson, QuadraticSolutionsAreExactOnRegularGrids) {
  // u = x^2 + 0.5 y: lap u = 2, du/dn = 0 on the left edge (n = -x), u_nn = lap u there;
  // with a reaction term, lap u - kappa u = 2 - kappa u (the Taylor row must account for it).
  for (double kappa : {0.0, 25.0})
  for (auto variant : {LaplacianVariant::sum, LaplacianVariant::naive, LaplacianVariant::basic_inverse,
                       LaplacianVariant::full_inverse}) {
    for (auto left : {BoundaryCondition::dirichlet, BoundaryCondition::neumann}) {
      for (auto form : {NeumannForm::taylor, NeumannForm::linear_extrapolation}) {
        SquareProblem p = square(16, 0.0, left);
        auto ops = make_operators<2, double>(p.x, 1.5 / 15, Weighting::wendland_c2);
        PoissonOptions opt;
        opt.laplacian = variant;
        opt.weighting = default_weighting(variant);
        opt.neumann = form;
        opt.diagonal_shift = 0.0;
        PoissonCoefficients<2, double> coef;
        coef.reaction.assign(p.x.size(), kappa);
        const PoissonOperator<2, double> a(*ops, p.bc, coef, opt);
        std::vector<double> exact(p.x.size()), values(p.x.size()), u(p.x.size(), 0.0);
        for (std::size_t i = 0; i < p.x.size(); ++i) {
          exact[i] = p.x[i][0] * p.x[i][0] + 0.5 * p.x[i][1];
          values[i] = p.bc.kind[i] == BoundaryCondition::interior    ? 2.0 - kappa * exact[i]
                      : p.bc.kind[i] == BoundaryCondition::dirichlet ? exact[i]
                                                                     : 0.0;
        }
        const krylov::Result r = solve(a, u, values);
        ASSERT_TRUE(r.converged()) << r.message;
        EXPECT_LT(relative_error(u, exact), 1e-9) << laplacian_name(variant) << " left=" << int(left) << " kappa=" << kappa;
      }
    }
  }
}

TEST(Poisson, SurfacePullBlendsTheInteriorRowWithItsDirichletValue) {
  // Rows pulled towards the exact solution keep it exact, whatever the weight (signs of row and
  // right-hand side); a weight near 1 makes the row Dirichlet; a pull alone fixes the level of an
  // otherwise all-Neumann system.
  SquareProblem p = square(16, 0.0, BoundaryCondition::neumann);
  auto ops = make_operators<2, double>(p.x, 1.5 / 15, Weighting::wendland_c2);
  PoissonOptions opt;
  opt.diagonal_shift = 0.0;
  std::vector<double> exact(p.x.size()), values(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    exact[i] = p.x[i][0] * p.x[i][0] + 0.5 * p.x[i][1];
    values[i] = p.bc.kind[i] == BoundaryCondition::interior ? 2.0 : p.bc.kind[i] == BoundaryCondition::dirichlet ? exact[i] : 0.0;
  }
  PoissonBoundary<2, double> bc = p.bc;
  bc.pull.assign(p.x.size(), 0.0);
  bc.pull_value = exact;
  int pulled = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (bc.kind[i] == BoundaryCondition::interior && i % 3 == 0 && i % 16 != 1)  // not the Neumann parents: their
      bc.pull[i] = 1.0 - std::pow(10.0, -double(pulled++ % 7));  // Taylor term fades with 1 - w (poisson.hpp)
  ASSERT_GT(pulled, 40);
  {
    const PoissonOperator<2, double> a(*ops, bc, {}, opt);
    std::vector<double> u(p.x.size(), 0.0);
    ASSERT_TRUE(solve(a, u, values).converged());
    EXPECT_LT(relative_error(u, exact), 1e-9);
  }
  // a Dirichlet-like pull: the point takes its pull value, here off the exact solution by 1
  const std::size_t c = 8 * 16 + 8;
  ASSERT_EQ(bc.kind[c], BoundaryCondition::interior);
  bc.pull[c] = 1.0 - 1e-12;
  bc.pull_value[c] = exact[c] + 1.0;
  {
    const PoissonOperator<2, double> a(*ops, bc, {}, opt);
    std::vector<double> u(p.x.size(), 0.0);
    ASSERT_TRUE(solve(a, u, values).converged());
    EXPECT_NEAR(u[c], exact[c] + 1.0, 1e-6);
    EXPECT_GT(std::abs(u[c + 1] - exact[c + 1]), 1e-3);  // and its neighbours feel it
  }
  // the level of an all-Neumann problem is fixed by a pull alone
  PoissonBoundary<2, double> confined = p.bc;
  for (auto& k : confined.kind)
    if (k == BoundaryCondition::dirichlet) k = BoundaryCondition::interior;
  using Operator = PoissonOperator<2, double>;
  EXPECT_EQ(Operator(*ops, confined, {}, opt).unconstrained_clumps().size(), 1u);
  confined.pull.assign(p.x.size(), 0.0);
  confined.pull_value.assign(p.x.size(), 0.0);
  confined.pull[c] = 0.5;
  EXPECT_TRUE(Operator(*ops, confined, {}, opt).unconstrained_clumps().empty());
  // bad data: a pull outside [0, 1), or values without pulls
  PoissonBoundary<2, double> bad = bc;
  bad.pull[c] = -0.1;
  EXPECT_THROW(Operator(*ops, bad, {}, opt), std::invalid_argument);
  bad.pull[c] = 1.0;
  EXPECT_THROW(Operator(*ops, bad, {}, opt), std::invalid_argument);
  bad.pull.clear();
  EXPECT_THROW(Operator(*ops, bad, {}, opt), std::invalid_argument);
}

TEST(Poisson, FiniteDifferenceNeumannIsOnlyFirstOrder) {
  double previous = 0;
  for (int m : {11, 21, 41}) {
    SquareProblem p = square(m, 0.0, BoundaryCondition::neumann);
    auto ops = make_operators<2, double>(p.x, 1.5 / (m - 1), Weighting::wendland_c2);
    PoissonOptions opt;
    opt.neumann = NeumannForm::finite_difference;
    const PoissonOperator<2, double> a(*ops, p.bc, {}, opt);
    std::vector<double> exact(p.x.size()), values(p.x.size()), u(p.x.size(), 0.0);
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      exact[i] = p.x[i][0] * p.x[i][0] + 0.5 * p.x[i][1];
      values[i] = p.bc.kind[i] == BoundaryCondition::interior ? 2.0 : p.bc.kind[i] == BoundaryCondition::dirichlet ? exact[i] : 0.0;
    }
    ASSERT_TRUE(solve(a, u, values).converged());
    const double e = relative_error(u, exact);
    EXPECT_GT(e, 1e-6);  // not exact
    if (previous > 0) EXPECT_NEAR(previous / e, 2.0, 0.6) << "m=" << m;  // halves with the spacing
    previous = e;
  }
}

namespace {

/// u = cos(2x) cosh(y) + exp(x) sin(y), lap u = -3 cos(2x) cosh(y); du/dn = -u_x on the left edge.
void smooth_field(const SquareProblem& p, std::vector<double>& exact, std::vector<double>& values) {
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double X = p.x[i][0], Y = p.x[i][1];
    exact[i] = std::cos(2 * X) * std::cosh(Y) + std::exp(X) * std::sin(Y);
    const double ux = -2 * std::sin(2 * X) * std::cosh(Y) + std::exp(X) * std::sin(Y);
    values[i] = p.bc.kind[i] == BoundaryCondition::interior    ? -3.0 * std::cos(2 * X) * std::cosh(Y)
                : p.bc.kind[i] == BoundaryCondition::dirichlet ? exact[i]
                                                               : -ux;
  }
}

PoissonOptions wall_options(LaplacianVariant variant, NeumannForm form) {
  PoissonOptions opt;
  opt.laplacian = variant;
  opt.weighting = default_weighting(variant);
  opt.neumann = form;
  opt.diagonal_shift = 0.0;
  return opt;
}

}  // namespace

TEST(Poisson, SecondOrderNeumannRowsAreExactForTangentialCurvature) {
  // u = x^2 + y^2: lap u = 4 but u_nn = 2 on the left edge, so the Taylor row (u_nn = lap u) is
  // first order; the second-order row takes the tangential curvature from the fit and is exact.
  for (auto variant : {LaplacianVariant::sum, LaplacianVariant::full_inverse})
    for (auto form : {NeumannForm::taylor, NeumannForm::second_order}) {
      SquareProblem p = square(21, 0.0, BoundaryCondition::neumann);
      auto ops = make_operators<2, double>(p.x, 2.5 / 20, Weighting::wendland_c2);
      const PoissonOperator<2, double> a(*ops, p.bc, {}, wall_options(variant, form));
      std::vector<double> exact(p.x.size()), values(p.x.size()), u(p.x.size(), 0.0);
      for (std::size_t i = 0; i < p.x.size(); ++i) {
        exact[i] = p.x[i][0] * p.x[i][0] + p.x[i][1] * p.x[i][1];
        values[i] = p.bc.kind[i] == BoundaryCondition::interior ? 4.0 : p.bc.kind[i] == BoundaryCondition::dirichlet ? exact[i] : 0.0;
      }
      ASSERT_TRUE(solve(a, u, values).converged());
      const double e = relative_error(u, exact);
      if (form == NeumannForm::second_order) EXPECT_LT(e, 1e-9) << laplacian_name(variant);
      else EXPECT_GT(e, 1e-4) << laplacian_name(variant);
    }
}

TEST(Poisson, SecondOrderNeumannRowsConvergeAtSecondOrder) {
  // With a Laplacian exact for every quadratic (full inversion) the Neumann wall is the limit:
  // Taylor rows give first order, second-order rows second order.
  std::vector<double> taylor, second;
  for (int m : {21, 41, 81}) {
    SquareProblem p = square(m, 0.0, BoundaryCondition::neumann);
    auto ops = make_operators<2, double>(p.x, 2.5 / (m - 1), Weighting::wendland_c2);
    for (auto form : {NeumannForm::taylor, NeumannForm::second_order}) {
      const PoissonOperator<2, double> a(*ops, p.bc, {}, wall_options(LaplacianVariant::full_inverse, form));
      std::vector<double> exact(p.x.size()), values(p.x.size()), u(p.x.size(), 0.0);
      smooth_field(p, exact, values);
      ASSERT_TRUE(solve(a, u, values).converged());
      (form == NeumannForm::taylor ? taylor : second).push_back(relative_error(u, exact));
    }
    std::printf("Delta = 1/%d: taylor %.3g, second_order %.3g\n", m - 1, taylor.back(), second.back());
  }
  for (std::size_t k = 1; k < second.size(); ++k) {
    EXPECT_GT(std::log2(second[k - 1] / second[k]), 1.8);
    EXPECT_LT(std::log2(taylor[k - 1] / taylor[k]), 1.3);
    EXPECT_LT(second[k], 0.1 * taylor[k]);
  }
}

TEST(Poisson, SumRowAtTheNeumannParentIsInconsistent) {
  // Why the sum version stays first order next to a Neumann wall whatever the wall row: on the
  // one-sided stencil of the wall's parent (boundary Delta to one side, 2.5 Delta to the other)
  // the sum Laplacian is exact only for linear fields and r^2, so its truncation error on a smooth
  // field does not fall with Delta; the full inversion's does (docs/decisions/023).
  for (auto variant : {LaplacianVariant::sum, LaplacianVariant::full_inverse}) {
    std::vector<double> parent_error;
    for (int m : {21, 81}) {
      SquareProblem p = square(m, 0.0, BoundaryCondition::neumann);
      auto ops = make_operators<2, double>(p.x, 2.5 / (m - 1), Weighting::wendland_c2);
      const PoissonOperator<2, double> a(*ops, p.bc, {}, wall_options(variant, NeumannForm::second_order));
      std::vector<double> exact(p.x.size()), values(p.x.size()), b(p.x.size()), y(p.x.size());
      smooth_field(p, exact, values);
      a.right_hand_side(values.data(), b.data());
      a.apply(exact.data(), y.data());
      const double dx2 = 1.0 / double((m - 1) * (m - 1));  // rows are normalised by ~ Delta^2
      double e = 0;
      for (int j = 2; j < m - 2; ++j) e = std::max(e, std::abs(y[j * m + 1] - b[j * m + 1]) / dx2);
      parent_error.push_back(e);
    }
    if (variant == LaplacianVariant::sum) {
      EXPECT_GT(parent_error[1], 0.1);  // O(1) in units of lap u (here |lap u| <= 4.6)
      EXPECT_LT(parent_error[0] / parent_error[1], 1.5);
    } else {
      EXPECT_GT(parent_error[0] / parent_error[1], 4.0);
    }
  }
}

TEST(Poisson, ScatteredDirichletErrorDecreasesUnderRefinement) {
  // lap u = f for u = exp(x) sin(2y) + x y, c = 60 %, h = 2.7 dx (§5.1.2.1 set-up)
  std::vector<double> errors;
  for (int m : {16, 32, 64}) {
    SquareProblem p = square(m, 0.6, BoundaryCondition::dirichlet);
    auto ops = make_operators<2, double>(p.x, 2.7 / (m - 1), Weighting::wendland_c2);
    const PoissonOperator<2, double> a(*ops, p.bc, {}, PoissonOptions{});
    std::vector<double> exact(p.x.size()), values(p.x.size()), u(p.x.size(), 0.0);
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      const double X = p.x[i][0], Y = p.x[i][1];
      exact[i] = std::exp(X) * std::sin(2 * Y) + X * Y;
      values[i] = p.bc.kind[i] == BoundaryCondition::interior ? -3.0 * std::exp(X) * std::sin(2 * Y) : exact[i];
    }
    ASSERT_TRUE(solve(a, u, values).converged());
    errors.push_back(relative_error(u, exact));
  }
  EXPECT_LT(errors[1], 0.6 * errors[0]);
  EXPECT_LT(errors[2], 0.6 * errors[1]);
}

TEST(Poisson, RejectsInconsistentBoundaryData) {
  SquareProblem p = square(8, 0.0, BoundaryCondition::neumann);
  auto ops = make_operators<2, double>(p.x, 1.5 / 7, Weighting::wendland_c2);
  auto bad = p.bc;
  bad.parent[8] = 8;  // its own parent
  EXPECT_THROW((PoissonOperator<2, double>(*ops, bad, {}, PoissonOptions{})), std::invalid_argument);
  bad = p.bc;
  bad.normal[8].setZero();
  EXPECT_THROW((PoissonOperator<2, double>(*ops, bad, {}, PoissonOptions{})), std::invalid_argument);
  bad = p.bc;
  bad.kind.pop_back();
  EXPECT_THROW((PoissonOperator<2, double>(*ops, bad, {}, PoissonOptions{})), std::invalid_argument);
}

}  // namespace gw
