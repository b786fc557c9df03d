// Steps 11-12 of §4.1: the pressure gradient (3.10) and the momentum equation (3.77) integrated
// by BDF1, BDF2 or the Adams-Bashforth form (table 3.1).
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/kernels/momentum.hpp"
#include "greenwater/operators_impl.hpp"
#include "greenwater/parallel.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::momentum(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  BackendOperators<B, Dim, Real>& ops = *state_.operators;
  const Real rho = Real(st.density), nu = Real(st.viscosity);
  // A point whose gradient stencil is ill-conditioned (all neighbours nearly on a line or plane:
  // the tip of a jet, a droplet) gets no pressure force: it flies ballistically. Its ridge-
  // regularised gradient is bounded but can still be orders of magnitude off.
  const ConstStencilView<Dim, Real> stencil = ops.stencil_view(state_.weighting.gradient);  // B_i and the flags
  std::vector<std::uint8_t> no_force(static_cast<std::size_t>(nf));
  for (Index i = 0; i < nf; ++i) no_force[i] = (stencil.quality[i] & (stencil_isolated | stencil_ill_conditioned)) != 0;
  std::vector<VecT> grad_p(static_cast<std::size_t>(n));
  ops.launch_gradient(state_.weighting.gradient, StridedSpan<const Real>{cloud_.pressure.data(), n, 1}, grad_p.data());
  for (Index i = 0; i < nf; ++i)
    if (no_force[i]) grad_p[i] = VecT::Zero();
  // Nearly flat stencils (a filament of spray, a droplet of three points) pass the inverse's
  // numerical guard (sqrt(eps)) but resolve nothing across the filament: the component of (3.10)
  // there is the neighbours' tiny offsets times their pressure differences over the tiny moment.
  // Measured: Lobovsky 2D at 2.5 mm, a spray point with two neighbours on a line (moment
  // eigenvalue ratio 1e-8) got grad p = 4e8 Pa/m from 233 Pa, flew off at 80 m/s and hit the
  // corner with 300 kPa. So (3.10) is kept only along the moment's eigenvectors whose eigenvalue
  // is at least gradient_resolution times the largest (the spread across at least ~0.1 of the
  // spread along); those directions get no pressure force, as an isolated point gets none.
  if (st.gradient_resolution > 0)
    parallel_for(B{}, nf, GradientResolutionKernel<Dim, Real>{stencil.renormalisation, no_force.data(), Real(st.gradient_resolution), grad_p.data()});
  state_.velocity_start.assign(cloud_.velocity.begin(), cloud_.velocity.begin() + nf);
  state_.acceleration_start.assign(cloud_.acceleration.begin(), cloud_.acceleration.begin() + nf);
  const bool history = steps_ > 0;
  const double rt = history && dt_previous_ > 0 ? double(dt) / dt_previous_ : 1.0;
  const VelocityScheme scheme = history ? st.velocity_scheme : VelocityScheme::bdf1;
  const Real c0 = Real((1 + rt) / (1 + 2 * rt)), c1 = Real(1 + rt), c2 = Real(rt * rt / (1 + rt));
  parallel_for(B{}, nf,
               VelocityUpdateKernel<Dim, Real>{scheme, dt, rho, nu, c0, c1, c2, gravity_, grad_p.data(), state_.viscous.data(),
                                               state_.velocity_start.data(), velocity_previous_.data(),
                                               state_.acceleration_start.data(), cloud_.acceleration_previous.data(),
                                               cloud_.acceleration.data(), cloud_.velocity.data()});
  velocity_previous_ = state_.velocity_start;
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::momentum(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
