// The adaptive time step (§3.8.4): CFL (3.86), the pair bound (3.99)-(3.100), the viscous and
// acceleration bounds, growth and the user's limits; reports which bound set the step.
#include "greenwater/solver/fluid_solver.hpp"

#include <cmath>
#include <limits>

#include "greenwater/parallel.hpp"

namespace gw {

/// Adaptive step (§3.8.4): the smallest time in which two neighbours, moving with their current
/// velocities, come closer than Delta_min (3.99)-(3.100) (but not below 1/20 of the CFL step),
/// limited by the CFL bound
/// eps_c Delta / |u_i| (3.86), the explicit-viscosity bound eps_nu (1/2)^d Delta^2 / nu ((3.84), with
/// Delta^2: the bound must have units of time), an acceleration bound sqrt(0.1 Delta / |a|max) (a
/// point starting from rest moves at most Delta/20 in its first step), growth by at most
/// max_growth per step, and the user's maximum.
template <int Dim, class Real>
Real FluidSolver<Dim, Real>::choose_time_step(const NeighbourLists& nb, std::string& why) const {
  const SolverSettings& st = settings_;
  why = "fixed";
  if (st.fixed_time_step) return Real(st.time_step);
  const Index n = n_fluid_;
  const VecT* x = cloud_.position.data();
  const VecT* u = cloud_.velocity.data();
  const Index* off = nb.offsets.data();
  const Index* idx = nb.indices.data();
  const double dmin2 = std::pow(st.min_distance * double(delta_), 2);
  const double d = double(delta_);
  const bool wall_pairs = st.time_step_wall_pairs;
  const bool pair_bound = st.min_distance > 0;
  std::vector<double> limit(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> by_pair(static_cast<std::size_t>(n), 0);
  double* lim = limit.data();
  std::uint8_t* bp = by_pair.data();
  parallel_for(backend::OpenMP{}, n, [=](Index i) {
    double best = std::numeric_limits<double>::infinity();
    const double ui = double(u[i].norm());
    if (ui > 0) best = st.cfl * d / ui;  // (3.86)
    bp[i] = 0;
    for (Index k = off[i]; pair_bound && k < off[i + 1]; ++k) {
      const Index j = idx[k];
      if (!wall_pairs && j >= n) continue;
      const Eigen::Matrix<double, Dim, 1> xij = (x[i] - x[j]).template cast<double>();
      const Eigen::Matrix<double, Dim, 1> uij = (u[i] - u[j]).template cast<double>();
      const double uu = uij.squaredNorm(), xu = xij.dot(uij), xx = xij.squaredNorm();
      if (!(uu > 0) || !(xu < 0) || xx <= dmin2) continue;  // separating, or already closer (handled by PBD)
      const double disc = xu * xu + uu * (dmin2 - xx);        // (3.100)
      if (disc < 0) continue;                                 // they pass each other farther than Delta_min
      const double t = (-std::sqrt(disc) - xu) / uu;          // the smaller positive root
      if (t > 0 && t < best) {
        best = t;
        bp[i] = 1;
      }
    }
    lim[i] = best;
  });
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
#define GW_INSTANTIATE(D, R) template R FluidSolver<D, R>::choose_time_step(const NeighbourLists&, std::string&) const;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
