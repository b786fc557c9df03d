// Step 10 of §4.1: the Krylov solve of the pressure equation, warm-started from the last
// pressure, preconditioned by AMG or the diagonal.
#include "greenwater/solver/fluid_solver.hpp"

#include <cmath>
#include <stdexcept>

#include "greenwater/krylov.hpp"
#include "greenwater/krylov/amg.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::solve_pressure(StepReport& rep) {
  const SolverSettings& st = settings_;
  const Index n = cloud_.size();
  std::vector<Real> p(cloud_.pressure);
  for (Index i = 0; i < n; ++i)
    if (state_.boundary.kind[i] == BoundaryCondition::dirichlet) p[i] = state_.values[i];
  krylov::Control control;
  control.tolerance = st.max_error;
  control.max_iterations = st.max_iterations;
  krylov::Result kr;
  // AMG only where the equation has Dirichlet points: on the confined (all-Neumann, shifted)
  // cavity it converged in 10 iterations a step but the flow went unstable at t = 18.7 s (50^2;
  // Jacobi runs to 30 s), so the singular case keeps Jacobi. auto: from 1k rows in 2D, from 50k
  // in 3D, where Jacobi's iterations (which grow with the cloud) cost more than the V-cycle
  // (2D dam break, the Krylov phase per step with Jacobi / AMG: 1.5 / 4.8 ms at 300 points,
  // 7.0 / 4.7 ms at 1 250, 21 / 10 ms at 2 600, docs/decisions/036-cached-pair-weights-and-a-cheaper-amg-set-up.md;
  // 3D x0.89 at 14k, and with 6 sqrt(g H) x1.1 at 64k, x1.7 at 216k rows,
  // docs/decisions/025-sound-speed-mach-0.1.md).
  const Index amg_rows = Dim == 2 ? 1000 : 50000;
  const bool use_amg = !rep.singular && (st.preconditioner == Preconditioner::amg || (st.preconditioner == Preconditioner::automatic && n >= amg_rows));
  // The pressure, then (density_correction > 0) the position-only density correction's phi on
  // the same operator and preconditioner, from zero to a loose tolerance: it only has to take a
  // fraction of the density error out, and the next step sees what is left.
  std::vector<Real>& phi = state_.density_potential;
  phi.clear();
  krylov::Control loose = control;
  loose.tolerance = st.density_correction_tolerance;
  auto both = [&](const auto& preconditioner) {
    kr = krylov::solve(st.solver, *state_.poisson, preconditioner, state_.rhs.data(), p.data(), control);
    if (!state_.density_rhs.empty()) {
      phi.assign(static_cast<std::size_t>(n), Real(0));
      const krylov::Result kd = krylov::solve(st.solver, *state_.poisson, preconditioner, state_.density_rhs.data(), phi.data(), loose);
      rep.density_iterations = kd.iterations;
    }
  };
  if (use_amg) {
    both(krylov::AmgPreconditioner<Real, B>(state_.poisson->assemble()));
  } else if (st.preconditioner != Preconditioner::none) {
    both(krylov::JacobiPreconditioner<Real, B>(*state_.poisson));
  } else {
    both(krylov::IdentityPreconditioner<Real, B>{n});
  }
  bool finite = true;
  for (Real v : p) finite &= std::isfinite(double(v));
  for (Real v : phi) finite &= std::isfinite(double(v));
  if (!finite) throw std::runtime_error("pressure solve produced non-finite values (" + kr.message + ") at t = " +
                                        std::to_string(time_) + " s; reduce the time step or check the case");
  rep.iterations = kr.iterations;
  rep.residual = kr.residual;
  rep.solver_status = krylov::status_name(kr.status);
  cloud_.pressure = p;
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::solve_pressure(StepReport&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
