// The strong-form boundary value problem  div(beta grad u) - kappa u = f  on a point cloud,
// as a linear operator for the Krylov solvers (thesis §3.6.1-3.6.2, §5.1.2).
//
// Rows (each normalised so that the diagonal is -1 - eps, the thesis's sign convention of
// (3.57)-(3.60) with the rows "multiplied by -1" where needed):
//   interior  (3.55)-(3.57): s_i [ sum_j a_ij (u_j - u_i) - kappa_i u_i ] - eps u_i = s_i f_i,
//             a_ij the Laplacian coefficients of the chosen variant times beta_i, plus the
//             WLS gradient coefficients (3.10) of  grad(beta) . grad(u);  s_i = 1 / sum_j a_ij.
//             Sum version: positive-stencil clamp 1 - min(1, x_ij . B_i o_i) (§3.6.2).
//   Dirichlet (3.53), (3.60): -u_b = -g.
//   Neumann   (3.17), (3.58): through the parent interior point p along the normal,
//             u_p - u_b - eps u_b = -d q  (+ lambda_L d^2 / 2 lap(u)_p with the Taylor
//             correction (3.19), (3.59), lap(u)_p = (f_p + kappa_p u_p) / beta_p: the reaction
//             part enters the row, the grad(beta) . grad(u) part is neglected); or the
//             linear extrapolation (3.18), which also
//             involves the WLS gradient at p; or second_order: the Taylor row with the tangential
//             curvature lap(u) - u_nn at p from a quadratic least-squares fit over p's neighbours,
//             lambda_L d^2 / 2 sum_k w_pk a_b . m(x_pk / h) (u_k - u_p) on the left-hand side.
//             d = ||x_b - x_p||, normals point out of the domain.
//   Robin:    the Neumann row of du/dn plus alpha u_b = g.
// The sum version is applied matrix-free (rows evaluated on the fly from the cloud); the
// other variants need the gradient stencils of every neighbour and are assembled at set-up.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "greenwater/operators.hpp"
#include "greenwater/sparse_matrix.hpp"

namespace gw {

enum class BoundaryCondition : std::uint8_t { interior = 0, dirichlet = 1, neumann = 2, robin = 3 };

/// How a Neumann or Robin row approximates du/dn at the wall (§3.2.2).
enum class NeumannForm : int {
  finite_difference = 0,  // (3.17): the one-sided difference to the parent
  taylor,                 // (3.19)/(3.59): plus lambda_L r_w times the Laplacian at the parent
  linear_extrapolation,   // (3.18): from the parent's WLS directional derivative
  second_order,           // (3.59) with u_nn = lap(u)_p - (lap(u) - u_nn)_p, the tangential part from a
                          // quadratic WLS fit at the parent: exact for quadratic fields (the Taylor
                          // form takes u_nn = lap(u)_p and is first order where u curves along the wall)
};

NeumannForm parse_neumann_form(const std::string& name);

/// How the sum-version operator applies its rows.
enum class PoissonStorage : int {
  matrix_free = 0,  // every coefficient evaluated on the fly in each product (§3.6.1)
  stored,           // interior coefficients evaluated once, kept aligned with the neighbour lists
};

PoissonStorage parse_poisson_storage(const std::string& name);

/// Which interior rows of the sum version get the positive-stencil clamp (§3.6.2).
enum class PositiveStencil : std::uint8_t {
  none = 0,            // no row: every row exact for linear fields
  all,                 // every row (the thesis)
  next_to_dirichlet,   // rows with a Dirichlet (free-surface) neighbour only
};
PositiveStencil parse_positive_stencil(const std::string& name);

struct PoissonOptions {
  LaplacianVariant laplacian = LaplacianVariant::sum;
  PoissonStorage storage = PoissonStorage::stored;
  LaplacianWeighting weighting = default_weighting(LaplacianVariant::sum);
  // §3.6.2, sum version: c_ij = 1 - min(1, x_ij . B_i o_i) keeps every coefficient positive but
  // breaks the row's exactness for linear fields where the stencil is one-sided (x . B o > 1).
  PositiveStencil positive_stencil = PositiveStencil::all;
  double diagonal_shift = 1e-8;  // eps_ii (§3.6.2), relative to the normalised diagonal
  NeumannForm neumann = NeumannForm::taylor;
  double lambda_laplacian = 1.0;  // lambda_L of (3.19), 0 < lambda_L <= 1
};

template <int Dim, class Real>
struct PoissonBoundary {
  std::vector<BoundaryCondition> kind;  // one per point
  std::vector<Vec<Dim, Real>> normal;   // outward unit normals (boundary points)
  std::vector<Index> parent;            // interior parent of Neumann / Robin points, else -1
  std::vector<Real> alpha;              // Robin coefficient (empty: none)
  // Interior rows blended with a Dirichlet row (a point partly on the free surface, the soft free
  // surface of free_surface.cpp): with w = pull_i in [0, 1) the normalised row R_i(p) = f_i / S_i
  // becomes (1 - w) [R_i(p) - f_i / S_i] + w [pull_value_i - p_i] = 0 (its diagonal stays -1, so
  // the relative residual keeps its meaning); w = 0 is the interior row, w -> 1 the Dirichlet row
  // p_i = pull_value_i. A Taylor Neumann row (3.59) whose parent is blended takes (1 - w) f_p as
  // the parent's Laplacian, fading with the parent's own equation. Empty: none.
  std::vector<Real> pull;
  std::vector<Real> pull_value;
  // Neumann rows that are the two-point difference (u_b - u_p) / |x_b - x_p| (3.17) whatever the
  // operator's Neumann form: the open boundaries' and inlets' rows, whose parents near a free surface
  // have too few neighbours for the Taylor or second-order terms. Empty: none.
  std::vector<std::uint8_t> two_point;
};

template <int Dim, class Real>
struct PoissonCoefficients {
  std::vector<Real> beta;                     // empty: beta = 1
  std::vector<Vec<Dim, Real>> beta_gradient;  // empty: the WLS gradient of beta
  std::vector<Real> reaction;                 // kappa, empty: 0
};

/// B: the backend of the products (apply) and of the Krylov solve over it; the set-up is host work.
template <int Dim, class Real, class B = backend::OpenMP>
class PoissonOperator {
 public:
  using backend_type = B;
  using VecT = Vec<Dim, Real>;
  PoissonOperator(Operators<Dim, Real>& ops, PoissonBoundary<Dim, Real> boundary,
                  PoissonCoefficients<Dim, Real> coefficients, PoissonOptions options);

  Index size() const { return n_; }
  /// True when products evaluate the coefficients on the fly (sum version, matrix_free storage).
  bool matrix_free() const { return !assembled_ && coefficients_.empty(); }
  const PoissonOptions& options() const { return options_; }

  /// y = A x (matrix-free for the sum version).
  void apply(const Real* x, Real* y) const;
  void diagonal(Real* d) const;
  /// The same operator as a CSR matrix.
  CsrMatrix<Real, B> assemble() const;
  /// b from the problem data: values[i] = f(x_i) on interior points, the boundary value
  /// (g for Dirichlet and Robin, q = du/dn for Neumann) on boundary points.
  void right_hand_side(const Real* values, Real* b) const;
  /// Number of rows whose stencil was degenerate (non-positive normalising sum); their
  /// corrections were dropped (plain weighted sum).
  Index degenerate_rows() const { return degenerate_; }
  /// Connected groups of points (through the matrix graph) with no Dirichlet or Robin row:
  /// each makes A singular (§3.6.2). Returns one representative point per group.
  std::vector<Index> unconstrained_clumps() const;

 private:
  struct Row {
    std::vector<Index> cols;
    std::vector<double> vals;
  };
  Row row(Index i) const;  // the normalised row, diagonal included
  struct SumRows;          // the launch of the sum-version kernels
  /// Unnormalised interior coefficients a_ij (columns = neighbours of i) and their sum.
  Row interior_coefficients(Index i, double& total) const;

  Operators<Dim, Real>& ops_;
  Index n_;
  PoissonBoundary<Dim, Real> bc_;
  PoissonOptions options_;
  std::vector<Real> beta_, reaction_, scale_, shift_, diag_, laplacian_factor_, parent_coefficient_;
  std::vector<VecT> bo_, grad_term_, parent_vector_;
  std::vector<Real> curvature_;           // second_order: a_b of each Neumann / Robin row, quadratic_terms<Dim> each
  std::vector<Mat<Dim, Real>> cb_;        // full inversion: C_i B_i of (3.38)
  std::vector<VecT> m_, p_;               // inversion versions: B^ 1 and B_G t_i; naive: P_i
  std::vector<Real> inv_omega_l_, inv_omega_g_, density_;
  std::vector<Mat<Dim, Real>> b_g_, b_l_;
  std::vector<std::uint8_t> clip_;  // per row: the positive-stencil clamp applies
  std::vector<Real> coefficients_;  // stored storage: s_i a_ij aligned with the neighbour lists
  bool assembled_ = false;
  CsrMatrix<Real, B> csr_;
  Index degenerate_ = 0;
};

}  // namespace gw
