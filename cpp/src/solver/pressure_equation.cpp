// Step 9 of §4.1, the pressure equation's system: the compatibility shift of the all-Neumann
// problem (§5.2), the quasi-compressible rows, a Dirichlet point per clump (§3.6.2) and the
// right-hand side.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>

#include "greenwater/operators_impl.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::assemble_pressure_equation(Real dt, StepReport& rep) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  Operators<Dim, Real>& ops = *state_.operators;  // the set-up reads the stencils through the interface
  PoissonOptions popt;
  popt.diagonal_shift = st.diagonal_shift;
  popt.lambda_laplacian = st.lambda_laplacian;
  popt.neumann = st.wall_neumann;
  popt.positive_stencil = *st.positive_stencil;
  bool any_dirichlet = false;
  for (auto k : state_.boundary.kind) any_dirichlet |= k == BoundaryCondition::dirichlet;
  rep.singular = !any_dirichlet;
  // All-Neumann (confined) flow, §5.2: the pressure is defined up to a constant, and a solution
  // exists only if the sources balance the wall fluxes (Gauss: sum of lap p dV = sum of dp/dn dA).
  // The discrete right-hand side does not: left alone, the shifted system's constant grows to
  // (mismatch / eps) and eps times it acts as a spurious uniform source and wall gradient
  // (measured, 50^2 cavity: a pressure level of 3e3 Pa against differences of 1e-2 Pa, interior
  // points driven to 1.7 times the lid speed). So the interior sources are shifted by their
  // mean mismatch first; the diagonal shift (1e-5) then only fixes the constant.
  if (rep.singular) {
    popt.diagonal_shift = std::max(popt.diagonal_shift, 1e-5);
    double source = 0, flux = 0;
    Index interior = 0;
    for (Index i = 0; i < nf; ++i)
      if (state_.boundary.kind[i] == BoundaryCondition::interior) {
        source += double(state_.values[i]);
        ++interior;
      }
    for (Index b = nf; b < n; ++b)
      if (state_.boundary.kind[b] == BoundaryCondition::neumann) flux += double(state_.values[b]);
    if (interior > 0) {
      const Real shift = Real((flux / double(delta_) - source) / double(interior));  // dA / dV = 1 / Delta
      for (Index i = 0; i < nf; ++i)
        if (state_.boundary.kind[i] == BoundaryCondition::interior) state_.values[i] += shift;
    }
  }
  // Quasi-compressible rows: the pressure propagates at a finite speed c_S (the pressure
  // propagation velocity of (3.69)), (1 / (rho c_S^2)) Dp/Dt = -div u. Taken implicitly over the
  // step, as in an implicit-Euler acoustic step, the interior rows become
  //   lap p - (p - p_n) / (c_S dt)^2 = rho lambda_F div u          (p_n the point's last pressure).
  // A steady field (hydrostatics) is unchanged; the term vanishes as c_S -> infinity and, at a
  // fixed CFL number, as Delta -> 0. An impulsive source is spread over ~Delta / (c_S dt) steps
  // instead of being forced in one, the overshoot that §3.6.3 blames for impact oscillations.
  // The first step has no last pressure (p_n = 0, not the field's): it is solved incompressible.
  state_.coefficients = PoissonCoefficients<Dim, Real>{};
  if (*st.sound_speed > 0 && steps_ > 0) {
    const Real kappa = Real(1) / (Real(*st.sound_speed) * Real(*st.sound_speed) * dt * dt);
    state_.coefficients.reaction.assign(static_cast<std::size_t>(n), Real(0));
    for (Index i = 0; i < nf; ++i)
      if (state_.boundary.kind[i] == BoundaryCondition::interior) {
        state_.coefficients.reaction[i] = kappa;
        state_.values[i] -= kappa * cloud_.pressure[i];
      }
  }
  state_.poisson = std::make_unique<PoissonOperator<Dim, Real, B>>(ops, state_.boundary, state_.coefficients, popt);
  if (!rep.singular) {
    // Every clump needs a Dirichlet point (§3.6.2): a clump without one gets its representative.
    const std::vector<Index> clumps = state_.poisson->unconstrained_clumps();
    if (!clumps.empty()) {
      for (Index r : clumps) {
        Index q = r >= nf ? cloud_.parent[r] : r;
        state_.boundary.kind[q] = BoundaryCondition::dirichlet;
        state_.boundary.normal[q] = VecT::Zero();
        state_.boundary.parent[q] = -1;
        state_.values[q] = 0;
        if (!state_.boundary.pull.empty()) state_.boundary.pull[q] = 0;
        if (q < nf) free_surface_[q] = 1;
        for (Index b = nf; b < n; ++b)
          if (state_.boundary.parent[b] == q) {
            state_.boundary.kind[b] = BoundaryCondition::dirichlet;
            state_.boundary.parent[b] = -1;
            state_.values[b] = 0;
          }
      }
      if (!state_.coefficients.reaction.empty())
        for (Index r : clumps) state_.coefficients.reaction[r >= nf ? cloud_.parent[r] : r] = 0;
      state_.poisson = std::make_unique<PoissonOperator<Dim, Real, B>>(ops, state_.boundary, state_.coefficients, popt);
    }
  }
  state_.rhs.resize(static_cast<std::size_t>(n));
  state_.poisson->right_hand_side(state_.values.data(), state_.rhs.data());
  // The position-only density correction (SolverSettings::density_correction) on the same operator with
  // homogeneous conditions: phi = 0 where p is given, no flux through the walls. A row that
  // became Dirichlet above loses its source; a confined flow's sources are shifted to mean zero
  // (the walls take no flux). The right-hand side is linear in the values, so the relaxation
  // zones' pull (a target pressure) is taken out by subtracting the rows of zero values.
  state_.density_rhs.clear();
  if (!state_.density_values.empty()) {
    std::vector<Real>& v = state_.density_values;
    double mean = 0;
    Index interior = 0;
    for (Index i = 0; i < n; ++i)
      if (state_.boundary.kind[i] != BoundaryCondition::interior) {
        v[i] = 0;
      } else {
        mean += double(v[i]);
        ++interior;
      }
    if (rep.singular && interior > 0)
      for (Index i = 0; i < n; ++i)
        if (state_.boundary.kind[i] == BoundaryCondition::interior) v[i] -= Real(mean / double(interior));
    state_.density_rhs.resize(static_cast<std::size_t>(n));
    state_.poisson->right_hand_side(v.data(), state_.density_rhs.data());
    if (!state_.boundary.pull.empty()) {
      std::vector<Real> zero(static_cast<std::size_t>(n), Real(0)), b0(static_cast<std::size_t>(n));
      state_.poisson->right_hand_side(zero.data(), b0.data());
      for (Index i = 0; i < n; ++i) state_.density_rhs[i] -= b0[i];
    }
  }
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::assemble_pressure_equation(R, StepReport&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
