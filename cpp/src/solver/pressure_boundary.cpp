// Step 9 of §4.1, the boundary rows of the pressure equation: the free-surface Dirichlet
// condition (3.53) and the wall Neumann condition (3.75).
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/kernels/pressure_boundary.hpp"
#include "greenwater/parallel.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::pressure_boundary_conditions() {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  const Real rho = Real(st.density), nu = Real(st.viscosity);
  const Real offset = Real(st.free_surface_offset) * delta_;
  // (3.53), p = p_air = 0 at the surface, offset beyond the point
  parallel_for(B{}, nf,
               FreeSurfaceDirichletKernel<Dim, Real>{free_surface_.data(), free_surface_normal_.data(), gravity_, rho, offset,
                                                     state_.boundary.kind.data(), state_.values.data()});
  const Real lambda_b = Real(st.lambda_b);
  // (3.75): n.grad p = rho n.[f - nu curl curl u - (1 + lambda_B) dg/dt + lambda_B a], with
  // curl curl u = grad(div u) - lap u (2.23) at the parent and a the parent's last acceleration.
  // The parent's next wall-normal acceleration is then n.[(1 + lambda_B) dg/dt - lambda_B a_n], so
  // its error against dg/dt is multiplied by -lambda_B each step: lambda_B = 1 (the thesis) never
  // damps it. Measured (Lobovsky 2D, 10 mm): the impact signal flips sign every step at 1
  // (oscillation index 13), and without the positive-stencil clamp it blows up; default 0.25.
  // The wall under a free-surface point is at its parent's pressure (a Dirichlet row).
  parallel_for(B{}, n - nf,
               WallNeumannKernel<Dim, Real>{nf, cloud_.parent.data(), cloud_.normal.data(), cloud_.acceleration.data(),
                                            state_.divergence_gradient.data(), state_.viscous.data(), gravity_, rho, nu,
                                            lambda_b, state_.boundary.kind.data(), state_.boundary.normal.data(),
                                            state_.boundary.parent.data(), state_.values.data()});
  // open boundaries and inlets: the thesis's simple difference (3.17) between b and its parent
  // (§3.9.2-3.9.3); the Taylor row's Laplacian and the second-order curvature at a parent near the
  // free surface behind an inlet, with a handful of neighbours, gave a row of 150 kPa and launched
  // a point (docs/decisions/030-inlets.md)
  state_.boundary.two_point.assign(static_cast<std::size_t>(n), 0);
  for (Index k = nf; k < n; ++k)
    if (cloud_.kind[k] == PointKind::open || cloud_.kind[k] == PointKind::inlet) state_.boundary.two_point[k] = 1;
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::pressure_boundary_conditions();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
