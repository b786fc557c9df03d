// Step 9 of §4.1, the boundary rows of the pressure equation: the free-surface Dirichlet
// condition (3.53) and the wall Neumann condition (3.75).
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::pressure_boundary_conditions() {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  const Real rho = Real(st.density), nu = Real(st.viscosity);
  const Real offset = Real(st.free_surface_offset) * delta_;
  for (Index i = 0; i < nf; ++i) {
    if (!free_surface_[i]) continue;
    // (3.53), p = p_air = 0 at the surface, offset beyond the point
    const Real load = -free_surface_normal_[i].dot(gravity_);
    state_.boundary.kind[i] = BoundaryCondition::dirichlet;
    state_.values[i] = rho * offset * std::max(Real(0), load);
  }
  const Real lambda_b = Real(st.lambda_b);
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
  }

}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::pressure_boundary_conditions();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
