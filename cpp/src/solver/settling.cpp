// Before t = 0: the initial fill settled under gravity with its velocity taken away after every
// step (a damped start).
//
// The flood fill's lattice stands Delta/2 off the walls it is aligned with; off any other wall it
// leaves a void of up to Delta (a floor 0.75 Delta below the first layer leaves 0.25 Delta).
// Started from rest, the water falls into those voids: 5 mm of void under the whole of a tank's
// water drove 0.4 m/s of sloshing that no damping takes out again, and a floating box or a
// submerged body never came to rest (docs/decisions/021-settling-the-initial-fill.md).
#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/solver/free_body.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::settle(int steps, const VecT& velocity) {
  if (steps <= 0) return;
  // the bodies held at rest where they are at t = 0; their laws and free-body state put back after
  struct Held {
    MotionLaw<Dim> law;
    std::shared_ptr<const FreeBodyProperties<Dim>> free;
    BodyMotion<Dim, double> now;
    BodyLoads<Dim> loads;
  };
  std::vector<Held> held;
  for (auto& bd : bodies_) {
    held.push_back(Held{bd.law, bd.free, bd.now, bd.loads});
    BodyMotion<Dim, double> rest = bd.now;
    rest.velocity = rest.acceleration = Vec<Dim, double>::Zero();
    rest.angular_velocity = rest.angular_acceleration = detail::zero_curl(static_cast<Curl<Dim, double>*>(nullptr));
    bd.law = [rest](double) { return rest; };
    bd.free = nullptr;
  }
  // the inlets held still (a null far field: no inflow, the boundary points at rest)
  std::vector<Inlet<Dim>> inlets = inlets_;
  for (auto& in : inlets_) in.field = nullptr;
  const double t0 = time_;
  for (int k = 0; k < steps; ++k) {
    step(std::numeric_limits<double>::infinity());
    for (Index i = 0; i < n_fluid_; ++i) {
      cloud_.velocity[i] = VecT::Zero();
      cloud_.acceleration[i] = cloud_.acceleration_previous[i] = VecT::Zero();
    }
    velocity_previous_.assign(static_cast<std::size_t>(n_fluid_), VecT::Zero());
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_[b].law = held[b].law;
    bodies_[b].free = held[b].free;
    bodies_[b].now = bodies_[b].next = held[b].now;
    bodies_[b].loads = held[b].loads;
  }
  inlets_ = std::move(inlets);
  time_ = t0;
  steps_ = 0;
  dt_previous_ = 0;
  for (Index i = 0; i < n_fluid_; ++i) cloud_.velocity[i] = velocity;
  velocity_previous_.assign(cloud_.velocity.begin(), cloud_.velocity.begin() + n_fluid_);
  place_bodies(time_);
}

#define GW_INSTANTIATE(D, R) \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::settle(int, const Vec<D, R>&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
