// Step 9 of §4.1, the interior rows of the pressure equation: the divergence (3.23), the
// divergence damping source (3.65)/(3.70) and the density-error source.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include <cmath>

#include "greenwater/kernels/position_based_dynamics.hpp"
#include "greenwater/kernels/pressure_sources.hpp"
#include "greenwater/solver/position_based_dynamics.hpp"
#include "greenwater/operators_impl.hpp"
#include "greenwater/parallel.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::pressure_sources(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  BackendOperators<B, Dim, Real>& ops = *state_.operators;
  const NeighbourView nb = ops.neighbours_view();
  state_.divergence.assign(static_cast<std::size_t>(n), Real(0));
  state_.divergence_gradient.assign(static_cast<std::size_t>(n), VecT::Zero());
  ops.launch_divergence(state_.weighting.gradient, cloud_.velocity.data(), state_.divergence.data());  // (3.23)
  ops.launch_gradient(state_.weighting.gradient, StridedSpan<const Real>{state_.divergence.data(), n, 1},
                      state_.divergence_gradient.data());
  state_.boundary = PoissonBoundary<Dim, Real>{};
  state_.boundary.kind.assign(static_cast<std::size_t>(n), BoundaryCondition::interior);
  state_.boundary.normal.assign(static_cast<std::size_t>(n), VecT::Zero());
  state_.boundary.parent.assign(static_cast<std::size_t>(n), -1);
  state_.values.assign(static_cast<std::size_t>(n), Real(0));
  const Real rho = Real(st.density);
  // No damping source within wall_damping_layers Delta of a wall: there the step's map of the
  // divergence, I - lambda_F dt D G L^-1, has negative eigenvalues (-0.19 in corners, 76 of 256
  // on a 16^2 box, research/projection_spectrum.py), so damping amplifies those modes.
  // Without the source in the first two layers the lowest eigenvalue is -0.005 (jittered
  // lattice; 0 on a regular one): the wall layers' divergence is left to the PBD.
  const Real d = delta_;
  parallel_for(B{}, nf,
               DampingSourceKernel<Dim, Real>{cloud_.position.data(), cloud_.velocity.data(), nb, nf, free_surface_.data(),
                                              state_.divergence.data(),
                                              Real(st.wall_damping_layers * st.wall_damping_layers) * d * d, Real(st.lambda_c),
                                              Real(st.c_min), d, Real(1) / dt, rho, state_.values.data()});
  // Optional density-error source (as in density-invariant ISPH): lap p += rho kappa (1 - rho_i /
  // rho_rest) / dt^2 with the PBD density of the last step, at points with no free surface within
  // h. Divergence damping only sees the velocity; in a confined flow a region whose points drift
  // apart (a void opening) is pulled together only by this term.
  if (*st.density_source > 0) {
    const Real kappa = Real(*st.density_source) * rho / (dt * dt);
    parallel_for(B{}, nf,
                 DensityErrorSourceKernel<Dim, Real>{nb, nf, free_surface_.data(), cloud_.parent.data(), density_.data(),
                                                     static_cast<Index>(density_.size()), kappa, rest_density_, false,
                                                     state_.values.data()});
  }
  // The position-only correction's rows (DensityErrorSourceKernel skipping wall neighbourhoods), solved after the
  // pressure (solve_pressure) and applied by advect(). rho_i is the Wendland sum over the
  // operators' neighbourhood h, not a PBD-sized radius (decision 026 measured h_P = 1.6 Delta): so narrow a sum reads a disordered
  // cloud as compressed, and a correction that removes that bias each step pushes the dam-break
  // front ahead (measured, docs/decisions/026-position-only-density-correction.md).
  state_.density_values.clear();
  if (*st.density_correction > 0) {
    const Real radius = h_;
    std::vector<Real> wide(static_cast<std::size_t>(nf));
    parallel_for(B{}, nf,
                 PbdDensityKernel<Dim, Real>{PbdCloud<Dim, Real>{cloud_.position.data(), nb, nf, radius, Real(0)}, wide.data()});
    state_.density_values.assign(static_cast<std::size_t>(n), Real(0));
    parallel_for(B{}, nf,
                 DensityErrorSourceKernel<Dim, Real>{nb, nf, free_surface_.data(), cloud_.parent.data(), wide.data(), nf,
                                                     Real(*st.density_correction), pbd_rest_density<Dim, Real>(d, radius), true,
                                                     state_.density_values.data()});
  }
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::pressure_sources(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
