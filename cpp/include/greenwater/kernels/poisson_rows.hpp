// Matrix-free rows of the pressure-Poisson-type operator, sum version (thesis (3.55)-(3.60)).
// See greenwater/poisson.hpp for the row definitions.
#pragma once

#include "greenwater/kernels/neighbour_loop.hpp"

namespace gw {

/// Terms of the quadratic least-squares basis m(x) = [x_1 .. x_d, x_1^2 / 2, x_1 x_2, .., x_d^2 / 2].
template <int Dim>
constexpr int quadratic_terms() { return Dim + Dim * (Dim + 1) / 2; }

template <int Dim, class Real>
GW_HOST_DEVICE inline void quadratic_basis(const Vec<Dim, Real>& x, Real* m) {
  int q = 0;
  for (int a = 0; a < Dim; ++a) m[q++] = x[a];
  for (int a = 0; a < Dim; ++a)
    for (int b = a; b < Dim; ++b) m[q++] = a == b ? Real(0.5) * x[a] * x[a] : x[a] * x[b];
}

template <int Dim, class Real>
struct SumPoissonRowData {
  const std::uint8_t* kind;            // BoundaryCondition
  const Vec<Dim, Real>* bo;            // B_i o_i (zero on degenerate rows)
  const Real* laplacian_factor;        // beta_i 2d / S_i
  const Vec<Dim, Real>* grad_term;     // B_i grad(beta)_i / omega_i
  const Real* scale;                   // s_i
  const Real* shift;                   // interior: -(s kappa + eps); boundary: the u_b coefficient
  const Index* parent;
  const Vec<Dim, Real>* parent_vector; // linear extrapolation: (d/2) B_p n_b / omega_p, else zero
  const Real* parent_coefficient;      // coefficient of u_p in a Neumann / Robin row (1, or the Taylor reaction term)
  const std::uint8_t* clip;            // per row: the positive-stencil clamp of §3.6.2 applies
  const Real* curvature;               // second-order Neumann rows: a_b per point (quadratic_terms), else null
  bool linear_extrapolation;
};

/// Value of a boundary row (Dirichlet (3.60), or Neumann / Robin through the parent (3.58)).
template <int Dim, class Real, class K>
GW_HOST_DEVICE inline Real boundary_row(const SumPoissonRowData<Dim, Real>& d, const Vec<Dim, Real>* x,
                                        const NeighbourView& nb, Real inv_radius, const Real* u, Index i) {
  const Real ui = u[i];
  if (d.kind[i] == 1) return -ui;
  const Index p = d.parent[i];
  Real v = d.parent_coefficient[i] * u[p] + d.shift[i] * ui;
  if (d.linear_extrapolation) {  // (3.18): the parent's WLS directional derivative
    const Vec<Dim, Real> xp = x[p];
    const Vec<Dim, Real> pv = d.parent_vector[i];
    const Real up = u[p];
    for_each_neighbour<Dim, Real>(nb, x, p, xp, [&](Index k, const Vec<Dim, Real>& xpk, Real r) {
      v += K::w(r * inv_radius) * pv.dot(xpk) * (u[k] - up);
    });
  } else if (d.curvature) {  // lambda_L d^2 / 2 times the tangential curvature at p, from the quadratic fit
    constexpr int nq = quadratic_terms<Dim>();
    const Real* a = d.curvature + static_cast<std::size_t>(i) * nq;
    const Vec<Dim, Real> xp = x[p];
    const Real up = u[p];
    for_each_neighbour<Dim, Real>(nb, x, p, xp, [&](Index k, const Vec<Dim, Real>& xpk, Real r) {
      Real m[nq];
      quadratic_basis<Dim, Real>(xpk * inv_radius, m);
      Real c(0);
      for (int q = 0; q < nq; ++q) c += a[q] * m[q];
      v += K::w(r * inv_radius) * c * (u[k] - up);
    });
  }
  return v;
}

/// The interior coefficient of neighbour j (3.57) before the row scale s_i: W_ij (beta_i 2d / S_i c_ij + g_i . x_ij),
/// c_ij = 1 - x_ij . B_i o_i, or 1 - min(1, x_ij . B_i o_i) on rows with the positive-stencil clamp.
template <int Dim, class Real, class K>
GW_HOST_DEVICE inline Real sum_coefficient(bool clip, const Vec<Dim, Real>& bo, const Vec<Dim, Real>& g, Real lf,
                                           const Vec<Dim, Real>& xij, Real r, Real inv_radius) {
  const Real xb = xij.dot(bo);
  const Real c = Real(1) - (clip && xb > Real(1) ? Real(1) : xb);
  return K::w(r * inv_radius) * (lf * c + g.dot(xij));
}

/// y = A u with every coefficient evaluated on the fly (matrix-free, §3.6.1).
template <int Dim, class Real, class K>
struct SumPoissonApplyKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  SumPoissonRowData<Dim, Real> d;
  const Real* u;
  Real* y;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (d.kind[i] != 0) {
      y[i] = boundary_row<Dim, Real, K>(d, x, nb, inv_radius, u, i);
      return;
    }
    const Vec<Dim, Real> xi = x[i];
    const Vec<Dim, Real> bo = d.bo[i];
    const Vec<Dim, Real> g = d.grad_term[i];
    const Real lf = d.laplacian_factor[i];
    const Real ui = u[i];
    const bool clip = d.clip[i] != 0;
    Real acc(0);
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index j, const Vec<Dim, Real>& xij, Real r) {
      acc += sum_coefficient<Dim, Real, K>(clip, bo, g, lf, xij, r, inv_radius) * (u[j] - ui);
    });
    y[i] = d.scale[i] * acc + d.shift[i] * ui;
  }
};

/// y = A u from stored interior coefficients: no weight evaluation in the product.
template <int Dim, class Real, class K>
struct SumPoissonStoredApplyKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  SumPoissonRowData<Dim, Real> d;
  const Real* coefficients;
  const Real* u;
  Real* y;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (d.kind[i] != 0) {
      y[i] = boundary_row<Dim, Real, K>(d, x, nb, inv_radius, u, i);
      return;
    }
    const Real ui = u[i];
    Real acc(0);
    for (Index e = nb.offsets[i]; e < nb.offsets[i + 1]; ++e) acc += coefficients[e] * (u[nb.indices[e]] - ui);
    y[i] = acc + d.shift[i] * ui;
  }
};

}  // namespace gw
