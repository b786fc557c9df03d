// Position-based volume conservation (thesis §3.8.3): the per-point kernels of the Jacobi
// iterations (3.92)-(3.98), with the Wendland C2 function of radius h_P. Launched by
// cpp/src/solver/position_based_dynamics.cpp; the choices are in solver/position_based_dynamics.hpp.
#pragma once

#include <cstdint>

#include "greenwater/kernels/free_surface.hpp"
#include "greenwater/kernels/neighbour_loop.hpp"
#include "greenwater/weighting.hpp"

namespace gw {

/// What every PBD kernel reads: the cloud (fluid points [0, fluid_count), then fixed points:
/// those before fixed_end stand for fluid (the far field's beyond an inlet) and weigh 1, the
/// rest are wall points), its lists, h_P and the wall points' weight.
template <int Dim, class Real>
struct PbdCloud {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Index fluid_count;
  Real radius;       // h_P
  Real wall_weight;
  Index fixed_end = 0;  // fixed fluid points are [fluid_count, fixed_end)

  GW_HOST_DEVICE Real weight(Index j) const { return j < fluid_count || j < fixed_end ? Real(1) : wall_weight; }
};

/// rho_i (3.92): sum_j w_j W(|x_ij| / h_P), self included, wall points weighted.
template <int Dim, class Real>
struct PbdDensityKernel {
  using W = weighting::WendlandC2;
  PbdCloud<Dim, Real> c;
  Real* density;

  GW_HOST_DEVICE void operator()(Index i) const {
    Real r = W::w(Real(0));
    for_each_neighbour_index(c.nb, i, [&](Index, Index j) {
      const Real q = (c.x[j] - c.x[i]).norm() / c.radius;
      if (q < 1) r += c.weight(j) * W::w(q);
    });
    density[i] = r;
  }
};

/// (3.92), (3.96)-(3.97) in one pass over the pairs: rho_i, the constraint C_i = rho_i /
/// (compression rho_rest) - 1 (clamped at zero unless two-sided), and
/// lambda_i = -C_i / (sum_k |grad_k C_i|^2 + eps); the pair factor grad_i W_ij / (rho_rest r_ij)
/// is kept per list entry for the position update.
template <int Dim, class Real>
struct PbdConstraintKernel {
  using W = weighting::WendlandC2;
  using V = Vec<Dim, Real>;
  PbdCloud<Dim, Real> c;
  Real inv_rest, target, eps;
  const std::uint8_t* two_sided;  // may be null
  Real* density;
  Real* lambda;
  Real* pair_factor;

  GW_HOST_DEVICE void operator()(Index i) const {
    const V* xp = c.x;
    const Real h = c.radius;
    Real r = W::w(Real(0));
    V gi = V::Zero();
    Real sum2 = 0;
    // dW/dq / (h r_ij) = -20 (1 - q)^3 / h^2 for Wendland C2: no division by r_ij, and zero for
    // coincident points (no direction) without a test
    const Real inv_h = Real(1) / h, c2 = Real(-20) * inv_h * inv_h;
    const V xi = xp[i];
    for_each_neighbour_index(c.nb, i, [&](Index k, Index j) {
      const V d = xi - xp[j];
      const Real q = d.norm() * inv_h;
      if (!(q < 1)) {
        pair_factor[k] = 0;
        return;
      }
      const Real wj = c.weight(j);
      r += wj * W::w(q);
      const Real a = Real(1) - q;
      const Real f = wj * c2 * (a * a * a);
      pair_factor[k] = f;
      const V g = f * d * inv_rest;  // grad_i W_ij / rho_rest
      gi += g;
      if (j < c.fluid_count) sum2 += g.squaredNorm();  // fixed points do not move: no k = j term
    });
    density[i] = r;
    const Real ci = r / target - Real(1);  // (3.92), clamped near a free surface
    if (!(ci > 0) && !(two_sided && two_sided[i] && ci < 0)) {
      lambda[i] = 0;
      return;
    }
    sum2 += gi.squaredNorm();
    lambda[i] = -ci / (sum2 + eps);
  }
};

/// (3.98): dx_i = sum_j (lambda_i + lambda_j) grad_i W_ij / rho_rest, at most max_step long.
/// With min_pair > 0 a fluid pair closer than min_pair is also pushed apart, each point by half
/// the overlap (a distance constraint of position-based dynamics): the density alone dilutes one
/// close pair among all the neighbours of a wide kernel.
template <int Dim, class Real>
struct PbdDisplacementKernel {
  using V = Vec<Dim, Real>;
  PbdCloud<Dim, Real> c;
  Real inv_rest, max_step, min_pair;
  const Real* lambda;
  const Real* pair_factor;
  V* displacement;

  GW_HOST_DEVICE void operator()(Index i) const {
    V d = V::Zero();
    for_each_neighbour_index(c.nb, i, [&](Index k, Index j) {
      const V x_ij = c.x[i] - c.x[j];
      d += (lambda[i] + lambda[j]) * pair_factor[k] * x_ij * inv_rest;
      if (min_pair > 0 && j < c.fluid_count) {
        const Real r = x_ij.norm();
        if (r < min_pair && r > Real(0)) d += Real(0.5) * (min_pair - r) / r * x_ij;
      }
    });
    const Real len = d.norm();
    if (len > max_step) d *= max_step / len;
    displacement[i] = d;
  }
};

/// x_i += dx_i.
template <int Dim, class Real>
struct PbdMoveKernel {
  const Vec<Dim, Real>* displacement;
  Vec<Dim, Real>* x;
  GW_HOST_DEVICE void operator()(Index i) const { x[i] += displacement[i]; }
};

/// Points with the two-sided constraint: no free-surface point in the stencil (nor the point).
struct PbdTwoSidedKernel {
  NeighbourView nb;
  Index fluid_count;
  const std::uint8_t* surface;
  const Index* parent;
  std::uint8_t* two_sided;

  GW_HOST_DEVICE void operator()(Index i) const {
    two_sided[i] = !(surface[i] != 0 || free_surface_in_stencil(nb, i, fluid_count, surface, parent));
  }
};

}  // namespace gw
