// Free-surface detection (thesis §3.5): the per-point kernels of the volume test (3.46)-(3.48)
// and the scan sphere (§3.5.2), and the free-surface normals next to walls. Launched by
// cpp/src/solver/free_surface.cpp, which explains the choices.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "greenwater/kernels/neighbour_loop.hpp"
#include "greenwater/kernels/patch_queries.hpp"
#include "greenwater/small_tensor.hpp"

namespace gw {

/// Flags a fluid point free surface: too few neighbours or isolated; else the neighbourhood
/// volume (3.46) below lambda_FS V_d (3.47)-(3.48), a preferred direction n_i = -B_i o_i / |B_i o_i|,
/// and a void scan sphere of radius `scan` centred Delta along n_i (or along the wall).
template <int Dim, class Real>
struct FreeSurfaceScanKernel {
  using VecT = Vec<Dim, Real>;
  const VecT* x;
  NeighbourView nb;
  const VecT* bo;                  // B_i o_i
  const Real* volume;              // (3.46)
  const std::uint8_t* quality;     // StencilFlag
  const PatchView<Dim, Real>* patches;
  Index patch_count;
  Real limit;                      // lambda_FS V_d
  Real delta;
  Real scan;                       // scan-sphere radius
  std::uint8_t* surface;
  VecT* normal;

  /// Void: no point nearer the centre x_i + Delta m than the scan radius, and the centre not
  /// inside a solid nor (unless along_wall) within the scan radius of one.
  GW_HOST_DEVICE bool void_at(Index i, const VecT& m, bool along_wall) const {
    const VecT centre = x[i] + delta * m;
    for (Index p = 0; p < patch_count; ++p) {
      const ClosestPoint<Dim, Real> c = closest_point(patches[p], centre, delta);
      if (c.found() && (c.signed_distance > Real(0) || (!along_wall && c.distance < scan))) return false;
    }
    Real nearest2 = std::numeric_limits<Real>::infinity();
    for_each_neighbour_index(nb, i, [&](Index, Index j) {
      const Real d2 = (x[j] - centre).squaredNorm();
      nearest2 = d2 < nearest2 ? d2 : nearest2;
    });
    return !(std::sqrt(nearest2) < scan);
  }

  GW_HOST_DEVICE void operator()(Index i) const {
    if (nb.offsets[i + 1] - nb.offsets[i] < Dim + 1 || (quality[i] & stencil_isolated)) {
      surface[i] = 1;
      return;
    }
    if (!(volume[i] < limit)) return;  // (3.47): an inner point
    const Real len = bo[i].norm();
    if (!(len * delta > Real(1e-6))) {
      surface[i] = 1;
      return;
    }
    const VecT n = -bo[i] / len;
    bool scan_void = void_at(i, n, false);
    // next to a wall: also scan along it, the normal with its wall-normal part removed
    for (Index p = 0; p < patch_count && !scan_void; ++p) {
      const ClosestPoint<Dim, Real> c = closest_point(patches[p], x[i], delta);
      if (!c.found()) continue;
      VecT t = n - n.dot(c.normal) * c.normal;
      const Real tl = t.norm();
      if (tl > Real(0.1)) scan_void = void_at(i, t / tl, true);
    }
    if (!scan_void) return;
    surface[i] = 1;
    normal[i] = n;
  }
};

/// The free-surface normal next to walls: for each wall (distinct boundary-point normal, at most
/// three) in the stencil, the part into the wall is removed, and a normal within 15 degrees of
/// parallel to it (|n . n_w| < 0.25) is made parallel.
template <int Dim, class Real>
struct FreeSurfaceWallNormalKernel {
  using VecT = Vec<Dim, Real>;
  NeighbourView nb;
  const VecT* wall_normal;   // the cloud's normals (boundary points)
  Index fluid_count;         // boundary points are those at or after it
  const std::uint8_t* surface;
  VecT* normal;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (!surface[i]) return;
    VecT m = normal[i];
    VecT seen[3];
    int count = 0;
    for_each_neighbour_index(nb, i, [&](Index, Index b) {
      if (b < fluid_count) return;
      bool repeat = false;
      for (int c = 0; c < count; ++c) repeat |= seen[c].dot(wall_normal[b]) > Real(0.99);
      if (repeat || count == 3) return;
      seen[count++] = wall_normal[b];
      const Real into = m.dot(wall_normal[b]);
      if (into > Real(0) || std::abs(into) < Real(0.25)) m -= into * wall_normal[b];
    });
    normal[i] = m;
  }
};

/// Is a free-surface point within i's stencil (a boundary point standing for its parent)?
GW_HOST_DEVICE inline bool free_surface_in_stencil(const NeighbourView& nb, Index i, Index fluid_count,
                                                   const std::uint8_t* surface, const Index* parent) {
  bool near = false;
  for_each_neighbour_index(nb, i, [&](Index, Index j) {
    near = near || surface[j < fluid_count ? j : parent[j]] != 0;
  });
  return near;
}

}  // namespace gw
