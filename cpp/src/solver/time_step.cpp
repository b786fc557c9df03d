// The adaptive time step (§3.8.4): CFL (3.86), the pair bound (3.99)-(3.100), the viscous and
// acceleration bounds, growth and the user's limits; reports which bound set the step.
#include "greenwater/solver/fluid_solver.hpp"

#include <cmath>
#include <limits>

#include "greenwater/kernels/time_step.hpp"
#include "greenwater/parallel.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

/// Adaptive step (§3.8.4): the smallest time in which two neighbours, moving with their current
/// velocities, come closer than Delta_min (3.99)-(3.100) (but not below 1/20 of the CFL step),
/// limited by the CFL bound
/// eps_c Delta / |u_i| (3.86), the explicit-viscosity bound eps_nu (1/2)^d Delta^2 / nu ((3.84), with
/// Delta^2: the bound must have units of time), an acceleration bound sqrt(0.1 Delta / |a|max) (a
/// point starting from rest moves at most Delta/20 in its first step), growth by at most
/// max_growth per step, the CFL bound of the moving walls, and the user's maximum.
template <int Dim, class Real, class B>
Real FluidSolver<Dim, Real, B>::choose_time_step(NeighbourView nb, std::string& why) const {
  const SolverSettings& st = settings_;
  why = "fixed";
  if (st.fixed_time_step) return Real(st.time_step);
  const Index n = n_fluid_;
  const VecT* u = cloud_.velocity.data();
  const double d = double(delta_);
  std::vector<double> limit(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> by_pair(static_cast<std::size_t>(n), 0);
  parallel_for(B{}, n,
               PairTimeStepKernel<Dim, Real>{cloud_.position.data(), u, nb, n, st.cfl, d,
                                             std::pow(st.min_distance * double(delta_), 2), st.min_distance > 0,
                                             st.time_step_wall_pairs, limit.data(), by_pair.data()});
  double dt = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < n; ++i)
    if (limit[i] < dt) {
      dt = limit[i];
      why = by_pair[i] ? "pairs" : "cfl";
    }
  auto cap = [&](double bound, const char* name) {
    if (bound < dt) {
      dt = bound;
      why = name;
    }
  };
  // The pairwise limit may cut the step to at most 1/20 of the global CFL step: at an impact two
  // points pressed to just above Delta_min would otherwise drive dt to zero (measured: the
  // Lobovsky runs stalled at dt ~ 1e-18 s); the PBD keeps such pairs apart.
  double umax = 0;
  for (Index i = 0; i < n; ++i) umax = std::max(umax, double(u[i].norm()));
  if (umax > 0 && dt < 0.05 * st.cfl * d / umax) {
    dt = 0.05 * st.cfl * d / umax;
    why = "pair_floor";
  }
  // (3.86) for the walls: a moving body's points move up to |g| (2.54) in the step; a wedge
  // dropped at 5 m/s into water at rest would otherwise cross several spacings in its first step
  double ubody = 0;
  for (const auto& bd : bodies_)
    for (Index p : bd.patches) {
      const auto q = static_cast<std::size_t>(p);
      for (const VecT& v : patches_[q].vertices())
        ubody = std::max(ubody, bd.now.point_velocity(patches_[q].transform().to_world(v).template cast<double>()).norm());
    }
  if (ubody > 0) cap(st.cfl * d / ubody, "body");
  if (st.viscosity > 0) cap(st.viscous_safety * std::pow(0.5, Dim) * d * d / st.viscosity, "viscous");
  double amax = double(gravity_.norm());
  for (Index i = 0; i < n; ++i) amax = std::max(amax, double(cloud_.acceleration[i].norm()));
  if (amax > 0) cap(std::sqrt(0.1 * d / amax), "acceleration");
  if (steps_ == 0 && st.initial_time_step > 0) {
    dt = st.initial_time_step;
    why = "initial";
  }
  if (dt_previous_ > 0) cap(st.max_growth * dt_previous_, "growth");
  cap(st.max_time_step, "max");
  if (!std::isfinite(dt) || dt <= 0) dt = 0.1 * d;  // nothing moves and nothing accelerates
  return Real(dt);
}
#define GW_INSTANTIATE(D, R) template R FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::choose_time_step(NeighbourView, std::string&) const;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
