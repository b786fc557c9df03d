// The viscous term's cap (cpp/src/solver/viscous_term.cpp): where the Laplacian (3.36) is
// nearly degenerate it is unbounded, so |lap u| is capped per point.
#pragma once

#include <cstdint>

#include "greenwater/kernels/neighbour_loop.hpp"
#include "greenwater/small_tensor.hpp"

namespace gw {

/// lap u_i = 0 where the stencil is isolated or degenerate; else |lap u_i| <= 4 d c_max / Delta^2,
/// c_max the largest relative speed to a neighbour.
template <int Dim, class Real>
struct ViscousCapKernel {
  NeighbourView nb;
  const Vec<Dim, Real>* u;
  const std::uint8_t* quality;  // StencilFlag of the Laplacian
  Real delta2;
  Vec<Dim, Real>* viscous;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (quality[i] & (stencil_isolated | stencil_degenerate)) {
      viscous[i] = Vec<Dim, Real>::Zero();
      return;
    }
    Real cmax = 0;
    for_each_neighbour_index(nb, i, [&](Index, Index j) {
      const Real c = (u[i] - u[j]).norm();
      cmax = cmax < c ? c : cmax;
    });
    const Real bound = Real(4 * Dim) * cmax / delta2;
    const Real m = viscous[i].norm();
    if (m > bound) viscous[i] *= bound / m;
  }
};

}  // namespace gw
