// Step 14 of §4.1: position-based volume conservation (§3.8.3) and what the correction does to
// the velocities.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>

#include "greenwater/kernels/position_based_dynamics.hpp"
#include "greenwater/operators_impl.hpp"
#include "greenwater/solver/position_based_dynamics.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::conserve_volume(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const NeighbourView nb = state_.operators->neighbours_view();
  std::vector<VecT> fluid(cloud_.position.begin(), cloud_.position.begin() + nf);
  // The points outside open boundaries and inlets stand for the fluid beyond, not a wall: they
  // are left out of the density, and the points next to them take the one-sided constraint, as
  // near a free surface (with wall weights a still tank's corner at an open end crept at mm/s)
  std::vector<VecT> walls;
  walls.reserve(static_cast<std::size_t>(cloud_.size() - nf));
  for (Index k = nf; k < cloud_.size(); ++k)
    if (cloud_.kind[k] != PointKind::open && cloud_.kind[k] != PointKind::inlet) walls.push_back(cloud_.position[k]);
  PbdSettings<Dim, Real> ps;
  ps.radius = Real(st.pbd_radius) * delta_;
  ps.min_pair = Real(st.pbd_min_pair) * delta_;
  ps.spacing = delta_;
  ps.compression = Real(st.compression);
  ps.relaxation = Real(st.pbd_relaxation);
  ps.iterations = st.pbd_iterations;
  ps.rest_density = rest_density_;
  ps.wall_weight = wall_weight_;
  // Two-sided constraint where no free-surface point is within h (> h_P): the bulk of the fluid.
  std::vector<std::uint8_t> two_sided(static_cast<std::size_t>(nf), 0);
  if (st.pbd_two_sided)
    parallel_for(B{}, nf, PbdTwoSidedKernel{nb, nf, free_surface_.data(), cloud_.parent.data(), two_sided.data()});
  for (Index k = nf; k < cloud_.size(); ++k)
    if (cloud_.kind[k] == PointKind::open || cloud_.kind[k] == PointKind::inlet) {
      const Index i = cloud_.parent[k];
      if (i >= 0 && i < nf) {
        two_sided[static_cast<std::size_t>(i)] = 0;
        for_each_neighbour_index(nb, i, [&](Index, Index j) {
          if (j < nf) two_sided[static_cast<std::size_t>(j)] = 0;
        });
      }
    }
  ps.two_sided = two_sided.data();
  // the far field's fluid behind the inlets, fixed and weighing as fluid (inflow.cpp)
  const std::vector<VecT> beyond = inlets_.empty() ? std::vector<VecT>{} : inflow_beyond(dt);
  ps.fixed_fluid = beyond.data();
  ps.fixed_fluid_count = static_cast<Index>(beyond.size());
  std::vector<VecT> advected(fluid);
  density_ = pbd_correct<Dim, Real, B>(fluid, walls, ps);
  for (Index i = 0; i < nf; ++i) {
    cloud_.position[i] = fluid[i];
    const VecT shift = fluid[i] - advected[i];
    // The velocity after the correction (settings.pbd_velocity). keep, the default: the PBD moves
    // points, the momentum is the pressure equation's. take_back: a correction against the
    // motion removes that velocity, down to rest; it only ever removes, so the zero-mean PBD
    // jitter becomes a drag that grows with resolution (a dam-break front 0.6 a behind at
    // T = 2.8). projection: u += dx / dt (position-based fluids); it turns the jitter into
    // spray and delays a thin front's impact (docs/decisions/001-pbd-velocity-density-source-and-step.md).
    VecT& u = cloud_.velocity[i];
    if (st.pbd_velocity == PbdVelocity::projection) {
      u += shift / dt;
    } else if (st.pbd_velocity == PbdVelocity::take_back) {
      const Real speed = u.norm();
      if (speed > Real(0)) {
        const VecT e = u / speed;
        const Real back = shift.dot(e) / dt;
        if (back < Real(0)) u += std::max(back, -speed) * e;
      }
    }
  }
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::conserve_volume(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
