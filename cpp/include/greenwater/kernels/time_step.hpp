// The adaptive time step's per-point bound (thesis §3.8.4): CFL (3.86) and the time to the
// closest approach of a fluid pair (3.99)-(3.100). Launched by cpp/src/solver/time_step.cpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "greenwater/kernels/neighbour_loop.hpp"

namespace gw {

/// limit_i = min(eps_c Delta / |u_i| (3.86), the smallest positive t at which a neighbour moving
/// with its current velocity comes within Delta_min (3.100)); pair_i says the pair bound set it.
/// Pairs already closer than Delta_min, or separating, are left to the PBD. In double.
template <int Dim, class Real>
struct PairTimeStepKernel {
  const Vec<Dim, Real>* x;
  const Vec<Dim, Real>* u;
  NeighbourView nb;
  Index fluid_count;
  double cfl, delta, min_distance2;
  bool pair_bound, wall_pairs;
  double* limit;
  std::uint8_t* pair;

  GW_HOST_DEVICE void operator()(Index i) const {
    using V = Eigen::Matrix<double, Dim, 1>;
    double best = std::numeric_limits<double>::infinity();
    const double ui = double(u[i].norm());
    if (ui > 0) best = cfl * delta / ui;  // (3.86)
    pair[i] = 0;
    if (pair_bound)
      for_each_neighbour_index(nb, i, [&](Index, Index j) {
        if (!wall_pairs && j >= fluid_count) return;
        const V xij = (x[i] - x[j]).template cast<double>();
        const V uij = (u[i] - u[j]).template cast<double>();
        const double uu = uij.squaredNorm(), xu = xij.dot(uij), xx = xij.squaredNorm();
        if (!(uu > 0) || !(xu < 0) || xx <= min_distance2) return;  // separating, or already closer
        const double disc = xu * xu + uu * (min_distance2 - xx);      // (3.100)
        if (disc < 0) return;                                         // they pass farther than Delta_min
        const double t = (-std::sqrt(disc) - xu) / uu;                // the smaller positive root
        if (t > 0 && t < best) {
          best = t;
          pair[i] = 1;
        }
      });
    limit[i] = best;
  }
};

}  // namespace gw
