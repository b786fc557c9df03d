// The interior sources of the pressure equation (thesis §3.6.3): the divergence-damping source
// (3.65) with the per-point damping (3.70). Launched by cpp/src/solver/pressure_sources.cpp.
#pragma once

#include <cstdint>

#include "greenwater/kernels/free_surface.hpp"
#include "greenwater/kernels/neighbour_loop.hpp"

namespace gw {

/// lap p_i = rho lambda_F,i div u_i (3.65), lambda_F,i = min(max(lambda_c c_max,i / Delta,
/// c_min / Delta), 1 / dt) (3.70), c_max,i the largest relative speed in the neighbourhood. No
/// source on Dirichlet (free-surface) rows, nor within the wall band (a boundary point within
/// sqrt(wall_band2) of the point, docs/decisions/007-no-damping-source-in-the-wall-band.md).
template <int Dim, class Real>
struct DampingSourceKernel {
  const Vec<Dim, Real>* x;
  const Vec<Dim, Real>* u;
  NeighbourView nb;
  Index fluid_count;
  const std::uint8_t* surface;
  const Real* divergence;  // (3.23)
  Real wall_band2, lambda_c, c_min, delta, cap, density;
  Real* source;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (surface[i]) return;  // a Dirichlet row
    if (wall_band2 > 0) {
      bool in_band = false;
      for_each_neighbour_index(nb, i, [&](Index, Index j) {
        in_band = in_band || (j >= fluid_count && (x[j] - x[i]).squaredNorm() < wall_band2);
      });
      if (in_band) return;
    }
    Real cmax = 0;  // c_max,i of (3.70)
    for_each_neighbour_index(nb, i, [&](Index, Index j) {
      const Real c = (u[i] - u[j]).norm();
      cmax = cmax < c ? c : cmax;
    });
    // (3.70), capped at 1/dt, the full BDF1 correction (3.68) beyond which the damping overshoots
    Real lambda_f = lambda_c * cmax / delta;
    const Real floor = c_min / delta;
    lambda_f = lambda_f < floor ? floor : lambda_f;
    lambda_f = cap < lambda_f ? cap : lambda_f;
    source[i] = density * lambda_f * divergence[i];  // (3.65)
  }
};

/// kappa (1 - rho_i / rho_rest) added to source_i at the points with no free surface in their
/// stencil: the density-error source (kappa = rho kappa_S / dt^2, rho_i the PBD density of the
/// last step) and the position-only density correction's rows (kappa its fraction, rho_i the
/// Wendland sum over h, pressure_sources.cpp). The correction also skips points with a wall point
/// in their stencil (`skip_walls`): walls truncate the sum too, and the wall weight is calibrated
/// for the first layer only, so a lattice at rest would read as off its rest density further in.
template <int Dim, class Real>
struct DensityErrorSourceKernel {
  NeighbourView nb;
  Index fluid_count;
  const std::uint8_t* surface;
  const Index* parent;
  const Real* density;
  Index density_count;  // points with a density
  Real kappa, rest_density;
  bool skip_walls;
  Real* source;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (surface[i] || i >= density_count) return;
    bool truncated = false;
    for_each_neighbour_index(nb, i, [&](Index, Index j) {
      truncated = truncated || (skip_walls && j >= fluid_count) || surface[j < fluid_count ? j : parent[j]] != 0;
    });
    if (!truncated) source[i] += kappa * (Real(1) - density[i] / rest_density);
  }
};

}  // namespace gw
