// Step 13 of §4.1: Lagrangian advection, (3.87)-(3.89).
#include "greenwater/solver/fluid_solver.hpp"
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
  for (Index i = 0; i < nf; ++i) {
    const VecT& un = cloud_.velocity[i];
    VecT dx;
    if (st.position_order == 1) dx = un * dt;
    else dx = (state_.velocity_start[i] + Real(0.5) * (un - state_.velocity_start[i])) * dt;
    if (st.position_order == 3 && history) dx += (cloud_.acceleration[i] - state_.acceleration_start[i]) * (dt * dt / Real(6));
    cloud_.position[i] += dx;
  }
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::advect(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
