// Free-surface detection (thesis §3.5, step 7 of §4.1).
#include <algorithm>
#include <cmath>
#include <limits>

#include "greenwater/kernels/free_surface.hpp"
#include "greenwater/operators_impl.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

/// Two steps:
///  1. candidates: the neighbourhood volume (3.46) below lambda_FS V_d (3.47)-(3.48);
///  2. validation by the scan sphere (§3.5.2): the sphere of radius R = scan_radius Delta centred
///     Delta from the point along n_i = -B_i o_i / |B_i o_i| (towards the void) must hold no
///     neighbour (fluid or boundary point) and its centre must not lie inside a solid; near a
///     wall the sphere is also tried along the wall (see below); otherwise the point is inner.
/// Fluid points with fewer than d + 1 neighbours, or flagged isolated by the
/// renormalisation, or with no preferred direction (|B_i o_i| ~ 0 at a small volume, a single
/// layer of points), are free surface: droplets and fragments keep p = p_air and fly under
/// gravity, and every clump has a Dirichlet point (§3.6.2).
/// Default lambda_FS = 0.5 (thesis: 0.3 for h = 2.8 Delta): on a lattice with h = 2.4 Delta the
/// sum-Laplacian weighting gives V / V_d = 0.06 (2D) / 0.26 (3D) on the surface layer and 0.94 /
/// 0.88 on the layer below, so 0.5 sits in the middle of the gap in both dimensions.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::detect_free_surface(BackendOperators<B, Dim, Real>& ops) {
  const Index n = ops.size();
  const Weighting w = default_weighting(LaplacianVariant::sum).laplacian;
  const ConstStencilView<Dim, Real> stencil = ops.stencil_view(w);  // B_i o_i and the flags
  std::vector<Real> volume(static_cast<std::size_t>(n));
  ops.launch_neighbourhood_volume(w, volume.data());
  const double hd = double(h_ / delta_);
  const Real vd = Real(M_PI * (Dim + 1) / 3.0 * std::pow(hd, Dim));  // (3.48)
  const Real limit = Real(settings_.free_surface_threshold) * vd;
  free_surface_.assign(static_cast<std::size_t>(n_fluid_), 0);
  free_surface_normal_.assign(static_cast<std::size_t>(n_fluid_), VecT::Zero());
  VecT* fsn = free_surface_normal_.data();
  const NeighbourView nb = ops.neighbours_view();
  std::vector<PatchView<Dim, Real>> views;
  for (const auto& p : patches_) views.push_back(p.view());
  if (!settings_.detect_free_surface) return;
  // The scan sphere at x + Delta m finds void when it holds no point and does not reach a solid
  // wall (walls are never void: a point pressed into a corner, whose projections lie just
  // outside the sphere, or a near-wall point without boundary points must stay inner).
  // Next to a wall the normal estimate leans towards the wall (the wall has one row of points,
  // the fluid several): the sphere is also tried along the wall, the normal with its wall-normal
  // part removed (there it may touch the wall it runs along; only a centre inside blocks).
  parallel_for(B{}, n_fluid_,
               FreeSurfaceScanKernel<Dim, Real>{ops.positions_view(), nb, stencil.renormalised_offset, volume.data(), stencil.quality,
                                                views.data(), static_cast<Index>(views.size()), limit, delta_,
                                                Real(settings_.scan_radius) * delta_, free_surface_.data(), fsn});
  // Free-surface normals next to walls (3.53 uses them for the hydrostatic extrapolation): for
  // each wall with a boundary point in the stencil, the normal loses its part into the wall (a
  // free surface cannot face a wall), and a normal within 15 degrees of parallel to the wall
  // (|n . n_w| < 0.25) is made parallel to it: at a still contact line the surface meets the
  // wall at right angles, and the one-sided stencil (one row of wall points against several of
  // fluid) tilts the estimate by up to ~7 degrees. Those tilts lower the Dirichlet values unevenly
  // and drive a surface jostle, measured on the still-water tanks (no positive-stencil clamp):
  // 2D H/20 2.2 % -> 0.9 % of sqrt(g H) with the into-wall rule; 3D Delta = 25 mm 4.1 % -> 0.11 %
  // with both rules (p = 0 on the surface points: 0.11 % too, but first-order pressure).
  parallel_for(B{}, n_fluid_,
               FreeSurfaceWallNormalKernel<Dim, Real>{nb, cloud_.normal.data(), n_fluid_, free_surface_.data(), fsn});
  for (Index i = 0; i < n_fluid_; ++i) {
    const Real l = fsn[i].norm();  // zero for droplets and fragments (p = p_air exactly)
    fsn[i] = l > Real(0.1) ? VecT(fsn[i] / l) : VecT::Zero();
  }
  for (Index i = 0; i < n_fluid_; ++i) cloud_.kind[i] = free_surface_[i] ? PointKind::free_surface : PointKind::fluid;
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::detect_free_surface(BackendOperators<GW_INSTANTIATION_BACKEND, D, R>&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
