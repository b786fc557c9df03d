// Step 9 of §4.1, the boundary rows of the pressure equation: the free-surface Dirichlet
// condition (3.53) and the wall Neumann condition (3.75).
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>

namespace gw {

template <int Dim, class Real>
void FluidSolver<Dim, Real>::pressure_boundary_conditions(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  const Real rho = Real(st.density), nu = Real(st.viscosity);
  const Real offset = Real(st.free_surface_offset) * delta_;
  for (Index i = 0; i < nf; ++i) {
    const Real w = surface_weight_[i];
    if (!(w > Real(0))) continue;
    const Real load = -free_surface_normal_[i].dot(gravity_);
    const Real dirichlet = rho * offset * std::max(Real(0), load);
    if (w >= Real(1)) {  // (3.53), p = p_air = 0 at the surface, offset beyond the point
      state_.boundary.kind[i] = BoundaryCondition::dirichlet;
      state_.values[i] = dirichlet;
    } else {  // partly on the surface (free_surface_blend): pulled towards (3.53) with weight w
      if (state_.boundary.pull.empty()) {
        state_.boundary.pull.assign(static_cast<std::size_t>(n), Real(0));
        state_.boundary.pull_value.assign(static_cast<std::size_t>(n), Real(0));
      }
      state_.boundary.pull[i] = w;
      state_.boundary.pull_value[i] = dirichlet;
    }
  }
  const Real lambda_b = Real(st.lambda_b), lambda_v = Real(st.lambda_b_velocity);
  for (Index b = nf; b < n; ++b) {
    const Index p = cloud_.parent[b];
    const VecT nrm = cloud_.normal[b];
    if (state_.boundary.kind[p] == BoundaryCondition::dirichlet) {  // the wall under a free-surface point: at its parent's pressure
      state_.boundary.kind[b] = BoundaryCondition::dirichlet;
      state_.values[b] = state_.values[p];
      continue;
    }
    state_.boundary.kind[b] = BoundaryCondition::neumann;
    state_.boundary.normal[b] = nrm;
    state_.boundary.parent[b] = p;
    // (3.75): n.grad p = rho n.[f - nu curl curl u - (1 + lambda_B) dg/dt + lambda_B a], with
    // curl curl u = grad(div u) - lap u (2.23) at the parent and a the parent's last acceleration.
    // The parent's next wall-normal acceleration is then n.[(1 + lambda_B) dg/dt - lambda_B a_n], so
    // its error against dg/dt is multiplied by -lambda_B each step: lambda_B = 1 (the thesis) never
    // damps it. Measured (Lobovsky 2D, 10 mm): the impact signal flips sign every step at 1
    // (oscillation index 13), and without the positive-stencil clamp it blows up; default 0.25.
    const VecT ccu = state_.divergence_gradient[p] - state_.viscous[p];
    const VecT dgdt = cloud_.acceleration[b];
    state_.values[b] = rho * nrm.dot(gravity_ - nu * ccu - (Real(1) + lambda_b) * dgdt + lambda_b * cloud_.acceleration[p]);
    // (3.74), the velocity form of the feedback: the parent's normal velocity relative to the wall
    // relaxes at the rate lambda_v / dt (it does not flip the sign of the wall-normal acceleration
    // every step as the acceleration form (3.75) does at lambda_B = 1).
    if (lambda_v > 0) state_.values[b] += rho * (lambda_v / dt) * nrm.dot(cloud_.velocity[p] - cloud_.velocity[b]);
  }

}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R>::pressure_boundary_conditions(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
