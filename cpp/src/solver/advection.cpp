// Step 13 of §4.1: Lagrangian advection, (3.87)-(3.89).
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/kernels/momentum.hpp"
#include "greenwater/operators_impl.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::advect(Real dt) {
  const SolverSettings& st = settings_;
  const Index nf = n_fluid_;
  const bool history = steps_ > 0;
  // Order 1: x += u_{n+1} dt (3.87 with the new velocity). Order 2: (3.88) as the Taylor series
  // about the start of the step, x += [u_n + 1/2 (u_{n+1} - u_n)] dt (the velocity change over
  // the step is the discrete acceleration). Order 3: plus the jerk term 1/6 (a_{n+1} - a_n) dt^2 (3.89).
  state_.position_start.assign(cloud_.position.begin(), cloud_.position.begin() + nf);
  parallel_for(B{}, nf,
               AdvectionKernel<Dim, Real>{st.position_order == 1 ? 1 : 2, st.position_order == 3 && history, dt,
                                          cloud_.velocity.data(), state_.velocity_start.data(), cloud_.acceleration.data(),
                                          state_.acceleration_start.data(), cloud_.position.data()});
  // The position-only density correction (SolverSettings::density_correction): x -= grad phi on
  // this step's stencils, so div(dx) = -density_correction e; the velocity is left alone. Points
  // whose gradient stencil is degenerate (isolated, ill-conditioned) are not moved, and no point
  // moves more than Delta / 4 in one step (the PBD's bound per iteration): phi is solved loosely,
  // and a compression at an impact must be taken out over a few steps, not thrown across a wall.
  if (!state_.density_potential.empty()) {
    const Real cap = Real(0.25) * delta_;
    BackendOperators<B, Dim, Real>& ops = *state_.operators;
    const Index n = cloud_.size();
    std::vector<VecT> g(static_cast<std::size_t>(n));
    ops.launch_gradient(state_.weighting.gradient, StridedSpan<const Real>{state_.density_potential.data(), n, 1}, g.data());
    const ConstStencilView<Dim, Real> stencil = ops.stencil_view(state_.weighting.gradient);
    for (Index i = 0; i < nf; ++i)
      if ((stencil.quality[i] & (stencil_isolated | stencil_ill_conditioned)) == 0) {
        const Real m = g[i].norm();
        cloud_.position[i] -= m > cap ? g[i] * (cap / m) : g[i];
      }
  }
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::advect(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
