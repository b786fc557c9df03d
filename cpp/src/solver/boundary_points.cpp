// Boundary points each step (thesis §3.4.2, figure 3.5, step 4 of §4.1) and the wall
// constraint on advected points.
#include <cmath>
#include <unordered_map>

#include "greenwater/kernels/boundary_points.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

namespace {

template <int Dim, class Real>
std::int64_t cell_key(const Vec<Dim, Real>& x, Real cell, int shift0 = 0, int shift1 = 0, int shift2 = 0) {
  const int s[3] = {shift0, shift1, shift2};
  std::int64_t key = 0;
  for (int a = 0; a < Dim; ++a) {
    const std::int64_t c = static_cast<std::int64_t>(std::floor(double(x[a]) / double(cell))) + s[a];
    key = key * 2097152 + (c + 1048576);  // 21 bits per axis
  }
  return key;
}

}  // namespace

/// Steps 1 and 4 of §4.1: last step's boundary points are discarded; every fluid point within
/// projection_distance of a solid patch is projected onto it; the projection becomes a boundary
/// point with the patch's normal (out of the fluid), the wall velocity (2.54) and acceleration
/// (2.55) of its body (fixed walls: the surface velocity of a lid, zero acceleration; a moving
/// body's are set again for the step's end by prescribe_wall_motion), and the fluid point
/// as its parent. Projections closer than merge_distance to an earlier one (several points
/// projecting onto one vertex of a convex corner) are dropped, in index order (deterministic).
/// Velocity of the boundary point (table 2.1): no-slip u_b = g; free-slip u_b = the parent's
/// tangential velocity plus the wall's normal velocity.
/// Open boundaries and inlets (steps 2-3, §3.9.2-3.9.3): every fluid point within 1.5 Delta of
/// the patch gets a boundary point at x_i - max(Delta, r_i) n (r_i its distance, n into the fluid),
/// so the row of points outside stays a spacing away when the fluid next to it is not held
/// Delta/2 off the patch (projected points went missing once a row had left: the outflow's
/// pressure then fell and the flow ran out); open: the parent's velocity and du/dt = 0 (2.30).
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::generate_boundary_points() {
  using CP = ClosestPoint<Dim, Real>;
  cloud_.resize(n_fluid_);  // step 1: last step's boundary points are discarded
  const Index nf = n_fluid_;
  const Real reach = Real(settings_.projection_distance) * delta_;
  const Real merge = Real(settings_.merge_distance) * delta_;
  // hits[p][k * nf + i]: the k-th projection of point i onto patch p (k < d). The first is the
  // closest point. In a corner a point is near several walls: the next query starts from the
  // point moved `reach` away from the walls found so far (along their inward normals), so the
  // closest primitive is then another wall; the point is projected onto that primitive's plane,
  // and the projection is kept if it lies within reach of the point and of the wall point found.
  std::vector<std::vector<CP>> hits(patches_.size());
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    auto& h = hits[p];
    h.assign(static_cast<std::size_t>(nf) * Dim, CP{});
    if (walls_[p].crossable()) {
      // an open boundary or inlet (§3.9.2-3.9.3): the fluid is not held Delta/2 off it, so every
      // point within 1.5 Delta gets one at x_i - max(Delta, r) n_in (the nearest row's kept, below)
      closest_points(patches_[p], Span<const VecT>{cloud_.position.data(), nf}, Span<CP>{h.data(), nf},
                     Real(1.5) * delta_);
      for (Index i = 0; i < nf; ++i) {
        CP& c = h[i];
        if (!c.found()) continue;
        c.point = cloud_.position[i] + std::max(delta_, c.distance) * c.normal;
        c.distance = std::max(delta_, c.distance);
      }
      continue;
    }
    closest_points(patches_[p], Span<const VecT>{cloud_.position.data(), nf}, Span<CP>{h.data(), nf}, reach);
    std::vector<VecT> shifted(static_cast<std::size_t>(nf));
    std::vector<CP> more(static_cast<std::size_t>(nf));
    for (int k = 1; k < Dim; ++k) {
      for (Index i = 0; i < nf; ++i) {
        VecT shift = VecT::Zero();
        for (int m = 0; m < k; ++m)
          if (h[m * nf + i].found()) shift += h[m * nf + i].normal;
        shifted[i] = cloud_.position[i] - reach * shift;
      }
      closest_points(patches_[p], Span<const VecT>{shifted.data(), nf}, Span<CP>{more.data(), nf}, Real(1.5) * reach);
      for (Index i = 0; i < nf; ++i) {
        const CP& c = more[i];
        if (!c.found() || !h[i].found()) continue;
        bool repeat = false;
        for (int m = 0; m < k; ++m) repeat |= h[m * nf + i].found() && h[m * nf + i].primitive == c.primitive;
        if (repeat || c.feature != Feature::interior) continue;
        const VecT& x = cloud_.position[i];
        const Real sd = (x - c.point).dot(c.normal);
        const VecT proj = x - sd * c.normal;
        if (!(sd < Real(0)) || -sd >= reach || (proj - c.point).norm() > Real(2) * reach) continue;
        CP q = c;
        q.point = proj;
        q.distance = -sd;
        q.signed_distance = sd;
        h[k * nf + i] = q;
      }
    }
  }
  std::unordered_map<std::int64_t, std::vector<Index>> grid;  // accepted boundary points by cell of size `merge`
  std::vector<VecT> bx, bn;
  std::vector<Index> bparent, bpatch;
  // the open boundaries' and inlets' points first, from the nearest row on: another row's that
  // falls within 0.75 Delta of one (the next row's, on the plane) is dropped
  std::vector<std::pair<Real, std::int64_t>> crossing;
  for (std::size_t p = 0; p < patches_.size(); ++p)
    if (walls_[p].crossable())
      for (Index i = 0; i < nf; ++i)
        if (hits[p][static_cast<std::size_t>(i)].found())
          crossing.push_back({hits[p][static_cast<std::size_t>(i)].distance, std::int64_t(p) * nf + i});
  std::sort(crossing.begin(), crossing.end());
  std::vector<std::pair<std::size_t, Index>> visits;  // (patch, point) in acceptance order
  for (const auto& c : crossing) visits.push_back({std::size_t(c.second / nf), Index(c.second % nf)});
  for (Index i = 0; i < nf; ++i)
    for (std::size_t p = 0; p < patches_.size(); ++p)
      if (!walls_[p].crossable()) visits.push_back({p, i});
  for (const auto& [p, i] : visits) {
      for (int k = 0; k < Dim; ++k) {
      const CP& c = hits[p][static_cast<std::size_t>(k * nf + i)];
      // a point (almost) on the wall gives no usable one-sided difference (3.58): no projection;
      // an open boundary's or inlet's point is a spacing behind its parent whatever its distance
      if (!c.found() || (c.distance < Real(0.05) * delta_ && !walls_[p].crossable())) continue;
      const Real apart = walls_[p].crossable() ? Real(0.75) * delta_ : merge;
      bool near = false;
      for (int o = 0; o < (Dim == 2 ? 9 : 27) && !near; ++o) {
        const int s0 = o % 3 - 1, s1 = (o / 3) % 3 - 1, s2 = Dim == 3 ? o / 9 - 1 : 0;
        auto it = grid.find(cell_key<Dim, Real>(c.point, merge, s0, s1, s2));
        if (it == grid.end()) continue;
        for (Index b : it->second)
          if ((bx[static_cast<std::size_t>(b)] - c.point).norm() < apart) {
            near = true;
            break;
          }
      }
      if (near) continue;
      grid[cell_key<Dim, Real>(c.point, merge)].push_back(static_cast<Index>(bx.size()));
      bx.push_back(c.point);
      bn.push_back(c.normal);
      bparent.push_back(i);
      bpatch.push_back(static_cast<Index>(p));
      }
  }
  const Index nb = static_cast<Index>(bx.size());
  cloud_.resize(nf + nb);
  for (Index b = 0; b < nb; ++b) {
    const Index k = nf + b;
    const auto& w = walls_[static_cast<std::size_t>(bpatch[b])];
    const VecT n = bn[b];
    const Index body = body_of_patch_.empty() ? -1 : body_of_patch_[static_cast<std::size_t>(bpatch[b])];
    const BodyMotion<Dim, Real>* motion = body >= 0 ? &wall_motion_[static_cast<std::size_t>(bpatch[b])] : nullptr;
    VecT g = w.surface_velocity - w.surface_velocity.dot(n) * n;  // a fixed wall's tangential surface velocity
    if (motion) g += motion->point_velocity(bx[b]);                // (2.54) on a moving body
    cloud_.position[k] = bx[b];
    cloud_.normal[k] = n;
    cloud_.parent[k] = bparent[b];
    cloud_.patch[k] = bpatch[b];
    cloud_.kind[k] = w.inlet  ? PointKind::inlet
                     : w.open ? PointKind::open
                     : w.free_slip ? PointKind::free_slip_wall
                                   : PointKind::wall;
    if (w.crossable()) {  // an open boundary: the parent's velocity; an inlet's far field is set by prescribe_inflow  // the velocity constant across an open boundary, its acceleration the parent's (2.30)
      cloud_.velocity[k] = cloud_.velocity[bparent[b]];
      // the velocity steady across it (the thesis's du/dt = 0 in (2.30)): with the parent's
      // acceleration instead, a current through a channel decelerated at the open end and the
      // pressure that built there stopped the flow (docs/decisions/029-open-boundary.md)
      cloud_.acceleration[k] = VecT::Zero();
      cloud_.pressure[k] = cloud_.pressure[bparent[b]];
      continue;
    }
    if (w.free_slip) {
      const VecT up = cloud_.velocity[bparent[b]];
      cloud_.velocity[k] = up - (up - g).dot(n) * n;
    } else {
      cloud_.velocity[k] = g;
    }
    cloud_.acceleration[k] = motion ? motion->point_acceleration(bx[b]) : VecT::Zero();  // (2.55)
    cloud_.pressure[k] = cloud_.pressure[bparent[b]];
  }
}

/// Walls are never crossed: a fluid point whose path this step crossed a solid patch and that
/// ended behind it is put back wall_clearance x Delta in front of the nearest wall point (the
/// point it came from if the nearest point says it is not behind); a point closer than the
/// clearance to the inside of a wall face is moved out to the clearance. Its velocity relative
/// to the wall loses the component into the wall.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::enforce_walls(const std::vector<VecT>& before) {
  const Real clear = Real(settings_.wall_clearance) * delta_;
  const Real reach = Real(3) * delta_ + clear;
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    if (walls_[p].crossable()) continue;  // fluid crosses an open boundary or inlet (remove_outside removes it behind)
    WallConstraintKernel<Dim, Real> k;
    k.patch = patches_[p].view();
    k.surface_velocity = walls_[p].surface_velocity;
    k.clearance = clear;
    k.reach = reach;
    k.start = before.data();
    k.x = cloud_.position.data();
    k.u = cloud_.velocity.data();
    if (!body_of_patch_.empty() && body_of_patch_[p] >= 0) {
      k.moving = true;
      k.motion = wall_motion_[p];
      k.previous = previous_pose_[p];
    }
    parallel_for(B{}, n_fluid_, k);
  }
}

#define GW_INSTANTIATE(D, R)                                          \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::generate_boundary_points();        \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::enforce_walls(const std::vector<Vec<D, R>>&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
