// Relaxation zones (thesis §3.9.4, relaxation_zone.hpp): after the momentum step the velocity of
// every fluid point in a zone is blended with the zone's target at t + dt by (3.101); zones in
// front of open boundaries may also blend the pressure equation's source with 0. The targets are
// host functions (a wave field) and a band zone asks the patch's BVH for the distance, so this
// phase runs on the host.
#include "greenwater/solver/fluid_solver.hpp"

#include <cmath>
#include <stdexcept>

#include "greenwater/geometry.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/waves/wave_field.hpp"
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

#define GW_INSTANTIATE(D, R)                                                                       \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::add_relaxation_zone(RelaxationZone<D>); \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::relax_velocity(R);                      \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::relax_sources();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
