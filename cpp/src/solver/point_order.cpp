// Memory locality: the fluid points sorted along a Morton curve every 25 steps, with every
// per-point array of the solver following them.
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/morton.hpp"
#include "solver_internal.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

using detail::compact;

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::sort_points() {
  if (steps_ % 25 != 0 || n_fluid_ == 0) return;
  cloud_.resize(n_fluid_);
  const std::vector<Index> order = morton_order<Dim, Real>(Span<const VecT>{cloud_.position.data(), n_fluid_}, h_);
  cloud_.reorder(order);
  std::vector<Index> o(order);
  compact(velocity_previous_, o);
  compact(density_, o);
  compact(free_surface_, o);
  compact(free_surface_normal_, o);
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::sort_points();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
