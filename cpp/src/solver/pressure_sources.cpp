// Step 9 of §4.1, the interior rows of the pressure equation: the divergence (3.23), the
// divergence damping source (3.65)/(3.70) and the density-error source.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include <cmath>

#include "greenwater/parallel.hpp"

namespace gw {

template <int Dim, class Real>
void FluidSolver<Dim, Real>::pressure_sources(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  Operators<Dim, Real>& ops = *state_.operators;
  const NeighbourLists& nb = ops.neighbours();
  state_.divergence.assign(static_cast<std::size_t>(n), Real(0));
  state_.divergence_gradient.assign(static_cast<std::size_t>(n), VecT::Zero());
  ops.divergence(state_.weighting.gradient, cloud_.velocity.data(), state_.divergence.data());  // (3.23)
  ops.gradient(state_.weighting.gradient, StridedSpan<const Real>{state_.divergence.data(), n, 1}, state_.divergence_gradient.data());
  state_.boundary = PoissonBoundary<Dim, Real>{};
  state_.boundary.kind.assign(static_cast<std::size_t>(n), BoundaryCondition::interior);
  state_.boundary.normal.assign(static_cast<std::size_t>(n), VecT::Zero());
  state_.boundary.parent.assign(static_cast<std::size_t>(n), -1);
  state_.values.assign(static_cast<std::size_t>(n), Real(0));
  const Real rho = Real(st.density);
  {
    const Index* off = nb.offsets.data();
    const Index* idx = nb.indices.data();
    const VecT* u = cloud_.velocity.data();
    const Real* dv = state_.divergence.data();
    Real* val = state_.values.data();
    const std::uint8_t* surface = free_surface_.data();
    const Real lc = Real(st.lambda_c), cmin = Real(st.c_min), d = delta_;
    const Real cap = Real(1) / dt;
    // No damping source within wall_damping_layers Delta of a wall: there the step's map of the
    // divergence, I - lambda_F dt D G L^-1, has negative eigenvalues (-0.19 in corners, 76 of 256
    // on a 16^2 box, research/projection_spectrum.py), so damping amplifies those modes.
    // Without the source in the first two layers the lowest eigenvalue is -0.005 (jittered
    // lattice; 0 on a regular one): the wall layers' divergence is left to the PBD.
    const Real wall_band2 = Real(st.wall_damping_layers * st.wall_damping_layers) * d * d;
    const VecT* xp = cloud_.position.data();
    parallel_for(backend::OpenMP{}, nf, [=](Index i) {
      if (surface[i]) return;  // a Dirichlet row
      if (wall_band2 > 0)
        for (Index k = off[i]; k < off[i + 1]; ++k)
          if (idx[k] >= nf && (xp[idx[k]] - xp[i]).squaredNorm() < wall_band2) return;
      Real cmax = 0;  // c_max,i of (3.70): the largest relative speed in the neighbourhood
      for (Index k = off[i]; k < off[i + 1]; ++k) cmax = std::max(cmax, (u[i] - u[idx[k]]).norm());
      // (3.70), capped at 1/dt, the full BDF1 correction (3.68) beyond which the damping overshoots
      const Real lambda_f = std::min(std::max(lc * cmax / d, cmin / d), cap);
      val[i] = rho * lambda_f * dv[i];  // (3.65): lap p = rho lambda_F div u
    });
  }
  // Optional density-error source (as in density-invariant ISPH): lap p += rho kappa (1 - rho_i /
  // rho_rest) / dt^2 with the PBD density of the last step, at points with no free surface within
  // h. Divergence damping only sees the velocity; in a confined flow a region whose points drift
  // apart (a void opening) is pulled together only by this term.
  if (*st.density_source > 0) {
    const Real kappa = Real(*st.density_source) * rho / (dt * dt);
    for (Index i = 0; i < nf; ++i) {
      if (free_surface_[i] || i >= static_cast<Index>(density_.size())) continue;
      bool near_surface = false;
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1] && !near_surface; ++k) {
        const Index j = nb.indices[k];
        near_surface = free_surface_[j < nf ? j : cloud_.parent[j]] != 0;
      }
      if (!near_surface) state_.values[i] += kappa * (Real(1) - density_[i] / rest_density_);
    }
  }
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R>::pressure_sources(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
