// Step 14 of §4.1: position-based volume conservation (§3.8.3) and what the correction does to
// the velocities.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>

#include "greenwater/solver/position_based_dynamics.hpp"

namespace gw {

template <int Dim, class Real>
void FluidSolver<Dim, Real>::conserve_volume(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  Operators<Dim, Real>& ops = *state_.operators;
  const NeighbourLists& nb = ops.neighbours();
  std::vector<VecT> fluid(cloud_.position.begin(), cloud_.position.begin() + nf);
  std::vector<VecT> walls(cloud_.position.begin() + nf, cloud_.position.end());
  for (Index k = 0; k < n - nf; ++k) walls[k] += cloud_.velocity[nf + k] * dt * Real(0);  // fixed walls
  PbdSettings<Dim, Real> ps;
  ps.radius = Real(st.pbd_radius) * delta_;
  ps.spacing = delta_;
  ps.compression = Real(st.compression);
  ps.relaxation = Real(st.pbd_relaxation);
  ps.iterations = st.pbd_iterations;
  ps.rest_density = rest_density_;
  ps.wall_weight = wall_weight_;
  // Two-sided constraint where no free-surface point is within h (> h_P): the bulk of the fluid.
  std::vector<std::uint8_t> two_sided(static_cast<std::size_t>(nf), 0);
  if (st.pbd_two_sided)
    for (Index i = 0; i < nf; ++i) {
      bool near_surface = free_surface_[i] != 0;
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1] && !near_surface; ++k) {
        const Index j = nb.indices[k];
        near_surface = j < nf ? free_surface_[j] != 0 : free_surface_[cloud_.parent[j]] != 0;
      }
      two_sided[i] = !near_surface;
    }
  ps.two_sided = two_sided.data();
  std::vector<VecT> advected(fluid);
  density_ = pbd_correct<Dim, Real>(fluid, walls, ps);
  // Optionally u(x + dx) ~ u + (grad u) dx, the first-order Taylor series (3.5) of the new
  // velocity field (its Jacobian on the step's cloud). Off by default: measured on the still-water
  // tank (Delta = H/10) it feeds back with the PBD push of points squeezed into corners (the wall
  // shear makes grad u large there) and the tank blows up within 1 s; with the points keeping
  // their velocity (the PBD moves are a small fraction of Delta) it stays at rest.
  {
    std::vector<VecT> u_all;
    std::vector<Mat<Dim, Real>> jac;
    if (st.pbd_velocity_update) {  // the Jacobian only when it is used
      u_all = cloud_.velocity;
      jac.resize(static_cast<std::size_t>(n));
      ops.jacobian(state_.weighting.gradient, u_all.data(), jac.data());
    }
    for (Index i = 0; i < nf; ++i) {
      cloud_.position[i] = fluid[i];
      const VecT shift = fluid[i] - advected[i];
      if (st.pbd_velocity_update && !free_surface_[i]) {
        // Limited (Barth-Jespersen): the carried velocity stays within the range of the
        // neighbourhood's velocities, component by component, so the update makes no new extremum.
        const VecT du = jac[i] * shift;
        VecT lo = u_all[i], hi = u_all[i];
        for (Index k = nb.offsets[i]; k < nb.offsets[i + 1]; ++k) {
          lo = lo.cwiseMin(u_all[nb.indices[k]]);
          hi = hi.cwiseMax(u_all[nb.indices[k]]);
        }
        Real phi = 1;
        for (int a = 0; a < Dim; ++a) {
          if (du[a] > Real(0)) phi = std::min(phi, (hi[a] - u_all[i][a]) / du[a]);
          else if (du[a] < Real(0)) phi = std::min(phi, (lo[a] - u_all[i][a]) / du[a]);
        }
        cloud_.velocity[i] += std::max(phi, Real(0)) * du;
      }
      // The velocity after the correction (settings.pbd_velocity). keep, the default: the PBD moves
      // points, the momentum is the pressure equation's. take_back: a correction against the
      // motion removes that velocity, down to rest; it only ever removes, so the zero-mean PBD
      // jitter becomes a drag that grows with resolution (a dam-break front 0.6 a behind at
      // T = 2.8). projection: u += dx / dt (position-based fluids); it turns the jitter into
      // spray and delays a thin front's impact (docs/decisions/pbd-velocity-and-step.md).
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
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R>::conserve_volume(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
