// Relaxation zones (thesis §3.9.4, relaxation_zone.hpp): after the momentum step the velocity of
// every fluid point in a zone is blended with the zone's target at t + dt by (3.101); zones in
// front of open boundaries may also blend the pressure equation's source with 0, and zones may
// relax the free-surface elevation by adding and removing surface points. The targets are
// host functions (a wave field) and a band zone asks the patch's BVH for the distance, so this
// phase runs on the host.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "greenwater/geometry.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/waves/wave_field.hpp"
#include "solver_internal.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::add_relaxation_zone(RelaxationZone<Dim> zone) {
  const std::string what = "relaxation zone '" + zone.name + "': ";
  for (int a = 0; a < Dim; ++a)
    if (!(zone.hi[a] > zone.lo[a])) throw std::invalid_argument(what + "max must exceed min along every axis");
  if (zone.axis < 0 || zone.axis >= Dim) throw std::invalid_argument(what + "axis out of range");
  if (zone.outer_side != 1 && zone.outer_side != -1) throw std::invalid_argument(what + "outer side must be +1 or -1");
  if (!(zone.beta > 0)) throw std::invalid_argument(what + "beta must be > 0");
  if (!(zone.rate >= 0) || !std::isfinite(zone.rate)) throw std::invalid_argument(what + "rate must be >= 0 (1/s)");
  if (zone.patch >= 0) {
    if (zone.patch >= static_cast<Index>(patches_.size())) throw std::invalid_argument(what + "patch index out of range");
    if (!(zone.width > 0) || !std::isfinite(zone.width)) throw std::invalid_argument(what + "width must be > 0 (m)");
  }
  relaxation_zones_.push_back(std::move(zone));
  return static_cast<Index>(relaxation_zones_.size()) - 1;
}

namespace {

/// x_R of point x in zone z (negative outside it) and the normal of its outer face into the fluid
/// there: a box's outer face, or for a band the direction from the patch's closest point to x.
template <int Dim, class Real>
double zone_coordinate(const RelaxationZone<Dim>& z, const std::vector<Patch<Dim, Real>>& patches,
                       const Vec<Dim, Real>& x, Vec<Dim, Real>* n) {
  if (z.patch < 0) {
    *n = Vec<Dim, Real>::Zero();
    (*n)[z.axis] = Real(-z.outer_side);
    return relaxation_coordinate(z, x);
  }
  if (!in_relaxation_box(z, x)) return -1.0;
  const ClosestPoint<Dim, Real> c = closest_point(patches[static_cast<std::size_t>(z.patch)], x, Real(z.width));
  if (!c.found()) return -1.0;  // nothing within width (a rounding past it gives x_R < 0: outside too)
  // on the patch itself the direction is undefined: take the side the outward normal does not face
  *n = c.distance > Real(0) ? Vec<Dim, Real>((x - c.point) / c.distance) : Vec<Dim, Real>(-c.normal);
  return 1.0 - double(c.distance) / z.width;
}

}  // namespace

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::relax_velocity(Real dt) {
  const double t = time_ + double(dt);
  for (const RelaxationZone<Dim>& z : relaxation_zones_) {
    if (!z.velocity) continue;
    parallel_for_dynamic(backend::OpenMP{}, n_fluid_, [&](Index i) {
      const VecT x = cloud_.position[i];
      VecT n;  // the outer face's normal into the fluid
      const double xr = zone_coordinate(z, patches_, x, &n);
      if (xr < 0) return;
      const double a = relaxation_weight(z.weighting, z.beta, xr);
      const Real alpha = Real(z.rate > 0 ? std::exp(-z.rate * (1.0 - a) * double(dt)) : a);
      VecT& u = cloud_.velocity[i];
      VecT target = VecT::Zero();
      if (z.target == RelaxationTarget::outgoing) {
        target = n * std::min(Real(0), n.dot(u));
      } else if (z.field) {
        Vec<Dim, double> xl;
        for (int a = 0; a < Dim; ++a) xl[a] = double(x[a]) - z.field_origin[a];
        const waves::Vec3d v = z.field->velocity(waves::at_point<Dim>(xl), t);
        if constexpr (Dim == 2) target = VecT(Real(v[0]), Real(v[2]));
        else target = VecT(Real(v[0]), Real(v[1]), Real(v[2]));
      }
      u = alpha * u + (Real(1) - alpha) * target;  // (3.101)
    });
  }
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::relax_sources() {
  for (const RelaxationZone<Dim>& z : relaxation_zones_) {
    if (!z.source) continue;
    parallel_for_dynamic(backend::OpenMP{}, n_fluid_, [&](Index i) {
      VecT n;
      const double xr = zone_coordinate(z, patches_, cloud_.position[i], &n);
      if (xr >= 0) state_.values[i] *= Real(relaxation_weight(z.weighting, z.beta, xr));  // b_target = 0
    });
  }
}

/// After the step's clean-up and inflow: the elevation of every zone with `elevation`, column by
/// column (width Delta along the horizontal axes, the last axis up). A column's elevation eta is
/// its top fluid point plus Delta/2 (as a wave probe reads it); (3.101) with the zone's alpha at
/// that point (a sponge's rate as in relax_velocity) asks for the change
/// D = (1 - alpha) (eta_target(t + dt) - eta). Each point stands for a Delta-high cell of its
/// column, so the change is made in whole points: where the column is off its target by more than
/// Delta/2, a point is added Delta above the top one (with its velocity, where no fluid point and
/// no wall is within Delta/2, inside the zone's box) or the top point is removed (a free-surface
/// point), with probability |D| / Delta (at most 1; a hash of the column and the step, so a run
/// repeats): on average (3.101) per step, without the bias a threshold on D would leave where
/// alpha is near 1, and no churn in columns within half a point of the target. The mass the
/// target's elevation asks for enters or leaves, which a stretch of the column in place would not
/// do (the volume conservation takes a stretch back as a density error).
template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::relax_elevation(Real dt, Index& removed) {
  removed = 0;
  const double t = time_ + double(dt);
  const double d = double(delta_);
  constexpr int up = Dim - 1;
  auto column_key = [d](const VecT& x) {
    std::int64_t k = 0;
    for (int a = 0; a < up; ++a) k = k * 2000003 + static_cast<std::int64_t>(std::floor(double(x[a]) / d)) + 1000000;
    return k;
  };
  // the fluid points by Delta-cell, for the room test of new points
  auto cell_key = [d](const Vec<Dim, double>& x, const std::array<int, Dim>& off) {
    std::int64_t k = 0;
    for (int a = 0; a < Dim; ++a) k = k * 2000003 + static_cast<std::int64_t>(std::floor(x[a] / d)) + off[a] + 1000000;
    return k;
  };
  std::vector<std::uint8_t> take(static_cast<std::size_t>(n_fluid_), 0);
  std::vector<VecT> x_new, u_new, a_new;
  std::vector<std::pair<std::size_t, int>> made_by;  // zone, count
  for (std::size_t zi = 0; zi < relaxation_zones_.size(); ++zi) {
    RelaxationZone<Dim>& z = relaxation_zones_[zi];
    if (!z.elevation) continue;
    struct Column {
      Index top = -1;
      int count = 0;
    };
    std::unordered_map<std::int64_t, Column> columns;
    std::unordered_map<std::int64_t, std::vector<Index>> cells;
    for (Index i = 0; i < n_fluid_; ++i) {
      const VecT& x = cloud_.position[i];
      VecT n;
      if (zone_coordinate(z, patches_, x, &n) < 0) continue;
      Column& c = columns[column_key(x)];
      ++c.count;
      if (c.top < 0 || x[up] > cloud_.position[c.top][up]) c.top = i;
      std::array<int, Dim> none{};
      cells[cell_key(x.template cast<double>(), none)].push_back(i);
    }
    auto room = [&](const Vec<Dim, double>& x) {
      std::array<int, Dim> off{};
      for (int a = 0; a < Dim; ++a) off[a] = -1;
      for (;;) {
        const auto it = cells.find(cell_key(x, off));
        if (it != cells.end())
          for (Index j : it->second)
            if ((cloud_.position[j].template cast<double>() - x).squaredNorm() < 0.25 * d * d) return false;
        int a = 0;
        while (a < Dim && ++off[a] > 1) off[a++] = -1;
        if (a == Dim) break;
      }
      for (std::size_t p = 0; p < patches_.size(); ++p) {
        if (walls_[p].crossable()) continue;
        const ClosestPoint<Dim, Real> c = closest_point(patches_[p], VecT(x.template cast<Real>()), Real(0.5) * delta_);
        if (c.found()) return false;  // within Delta/2 of a wall (or through it)
      }
      return in_relaxation_box(z, x);
    };
    int made = 0;
    for (const auto& kv : columns) {
      const Column& c = kv.second;
      const VecT& xt = cloud_.position[c.top];
      VecT n;
      const double xr = zone_coordinate(z, patches_, xt, &n);
      const double a = relaxation_weight(z.weighting, z.beta, xr);
      const double w = z.rate > 0 ? 1.0 - std::exp(-z.rate * (1.0 - a) * double(dt)) : 1.0 - a;
      Vec<Dim, double> xl;
      for (int k = 0; k < Dim; ++k) xl[k] = double(xt[k]) - z.field_origin[k];
      const double eta = xl[up] + 0.5 * d;
      const double target = z.field ? z.field->elevation(waves::at_point<Dim>(xl), t) : 0.0;
      const double off = target - eta, change = w * off;
      if (std::abs(off) <= 0.5 * d) continue;
      // splitmix64 of (zone, column, step): uniform in [0, 1)
      std::uint64_t hsh = static_cast<std::uint64_t>(kv.first) ^ (static_cast<std::uint64_t>(steps_) * 0x9E3779B97F4A7C15ull) ^
                          (static_cast<std::uint64_t>(zi) << 56);
      hsh += 0x9E3779B97F4A7C15ull;
      hsh = (hsh ^ (hsh >> 30)) * 0xBF58476D1CE4E5B9ull;
      hsh = (hsh ^ (hsh >> 27)) * 0x94D049BB133111EBull;
      hsh ^= hsh >> 31;
      if (double(hsh >> 11) * 0x1.0p-53 >= std::abs(change) / d) continue;
      if (change > 0) {
        Vec<Dim, double> xn = xt.template cast<double>();
        xn[up] += d;
        if (!room(xn)) continue;
        x_new.push_back(xn.template cast<Real>());
        u_new.push_back(cloud_.velocity[c.top]);
        a_new.push_back(cloud_.acceleration[c.top]);
        ++made;
      } else if (c.count > 1 && c.top < static_cast<Index>(free_surface_.size()) &&
                 free_surface_[c.top] && !take[c.top]) {
        take[c.top] = 1;
        ++z.removed;
        ++removed;
      }
    }
    made_by.emplace_back(zi, made);
  }
  if (removed > 0) {  // as remove_outside does: the fluid points kept, then this step's boundary points
    std::vector<Index> keep, all;
    keep.reserve(static_cast<std::size_t>(n_fluid_));
    for (Index i = 0; i < n_fluid_; ++i)
      if (!take[i]) keep.push_back(i);
    all = keep;
    for (Index b = n_fluid_; b < cloud_.size(); ++b) all.push_back(b);
    cloud_.reorder_subset(all);
    detail::compact(velocity_previous_, keep);
    detail::compact(density_, keep);
    detail::compact(free_surface_, keep);
    detail::compact(free_surface_normal_, keep);
    n_fluid_ = static_cast<Index>(keep.size());
  }
  for (const auto& [zi, made] : made_by) relaxation_zones_[zi].created += made;
  // at the free surface: pressure 0
  return append_fluid_points(x_new, u_new, a_new, std::vector<Real>(x_new.size(), Real(0)), 1);
}

#define GW_INSTANTIATE(D, R)                                                                       \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::relax_elevation(R, Index&);           \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::add_relaxation_zone(RelaxationZone<D>); \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::relax_velocity(R);                      \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::relax_sources();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
