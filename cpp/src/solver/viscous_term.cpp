// Step 8 of §4.1: the viscous term nu lap u with the Laplacian (3.36), all components in one pass.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>

#include "greenwater/kernels/laplacian.hpp"
#include "greenwater/parallel.hpp"

namespace gw {

template <int Dim, class Real>
void FluidSolver<Dim, Real>::viscous_term() {
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  Operators<Dim, Real>& ops = *state_.operators;
  state_.viscous.assign(static_cast<std::size_t>(n), VecT::Zero());
  std::vector<std::uint8_t> laplacian_flags(static_cast<std::size_t>(n));
  visit_weighting(state_.weighting.laplacian, [&](auto k) {  // (3.36), all components in one pass
    using K = decltype(k);
    parallel_for(backend::OpenMP{}, n,
                 SumVectorLaplacianKernel<Dim, Real, K>{ops.positions().data(), view(ops.neighbours()),
                                                        Real(1) / ops.radius(), cloud_.velocity.data(), state_.viscous.data(),
                                                        laplacian_flags.data()});
  });
  // Where the Laplacian's normalising sum is degenerate, (3.36) is undefined: no viscous force on
  // such a point; where it is nearly so (all neighbours on one side, a jet tip) (3.36) is unbounded:
  // |lap u| is capped at 4 d c_max / Delta^2 (c_max the largest relative speed to a neighbour),
  // above anything a resolved velocity field has (a regular lattice gives at most 2 d c_max / Delta^2).
  for (Index i = 0; i < nf; ++i) {
    if (laplacian_flags[i] & (stencil_isolated | stencil_degenerate)) {
      state_.viscous[i] = VecT::Zero();
      continue;
    }
    Real cmax = 0;
    const NeighbourLists& l = ops.neighbours();
    for (Index k = l.offsets[i]; k < l.offsets[i + 1]; ++k) cmax = std::max(cmax, (cloud_.velocity[i] - cloud_.velocity[l.indices[k]]).norm());
    const Real bound = Real(4 * Dim) * cmax / (delta_ * delta_);
    const Real m = state_.viscous[i].norm();
    if (m > bound) state_.viscous[i] *= bound / m;
  }

}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R>::viscous_term();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
