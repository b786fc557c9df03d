// Matrix-free rows of the pressure-Poisson-type operator, sum version (thesis (3.55)-(3.60)).
// See greenwater/poisson.hpp for the row definitions.
#pragma once

#include "greenwater/kernels/neighbour_loop.hpp"

namespace gw {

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
  bool positive_stencil;
  bool linear_extrapolation;
};

template <int Dim, class Real, class K>
struct SumPoissonApplyKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  SumPoissonRowData<Dim, Real> d;
  const Real* u;
  Real* y;

  GW_HOST_DEVICE void operator()(Index i) const {
    const std::uint8_t kind = d.kind[i];
    const Real ui = u[i];
    if (kind == 0) {  // interior, (3.57) with the positive-stencil clamp of §3.6.2
      const Vec<Dim, Real> xi = x[i];
      const Vec<Dim, Real> bo = d.bo[i];
      const Vec<Dim, Real> g = d.grad_term[i];
      const Real lf = d.laplacian_factor[i];
      Real acc(0);
      for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index j, const Vec<Dim, Real>& xij, Real r) {
        const Real xb = xij.dot(bo);
        const Real c = Real(1) - (d.positive_stencil && xb > Real(1) ? Real(1) : xb);
        acc += K::w(r * inv_radius) * (lf * c + g.dot(xij)) * (u[j] - ui);
      });
      y[i] = d.scale[i] * acc + d.shift[i] * ui;
    } else if (kind == 1) {  // Dirichlet (3.60)
      y[i] = -ui;
    } else {  // Neumann / Robin through the parent (3.58)
      const Index p = d.parent[i];
      Real v = u[p] + d.shift[i] * ui;
      if (d.linear_extrapolation) {  // (3.18): the parent's WLS directional derivative
        const Vec<Dim, Real> xp = x[p];
        const Vec<Dim, Real> pv = d.parent_vector[i];
        const Real up = u[p];
        for_each_neighbour<Dim, Real>(nb, x, p, xp, [&](Index k, const Vec<Dim, Real>& xpk, Real r) {
          v += K::w(r * inv_radius) * pv.dot(xpk) * (u[k] - up);
        });
      }
      y[i] = v;
    }
  }
};

}  // namespace gw
