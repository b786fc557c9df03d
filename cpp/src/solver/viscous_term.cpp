// Step 8 of §4.1: the viscous term nu lap u with the Laplacian (3.36), all components in one pass.
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/kernels/laplacian.hpp"
#include "greenwater/kernels/viscous_term.hpp"
#include "greenwater/operators_impl.hpp"
#include "greenwater/parallel.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::viscous_term() {
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  BackendOperators<B, Dim, Real>& ops = *state_.operators;
  state_.viscous.assign(static_cast<std::size_t>(n), VecT::Zero());
  std::vector<std::uint8_t> laplacian_flags(static_cast<std::size_t>(n));
  const Real* weight = ops.stencil_view(state_.weighting.laplacian).weight;  // cached W(r_ij / h)
  visit_weighting(state_.weighting.laplacian, [&](auto k) {  // (3.36), all components in one pass
    using K = decltype(k);
    parallel_for(B{}, n,
                 SumVectorLaplacianKernel<Dim, Real, K>{ops.positions_view(), ops.neighbours_view(),
                                                        Real(1) / ops.radius(), cloud_.velocity.data(), state_.viscous.data(),
                                                        laplacian_flags.data(), weight});
  });
  // Where the Laplacian's normalising sum is degenerate, (3.36) is undefined: no viscous force on
  // such a point; where it is nearly so (all neighbours on one side, a jet tip) (3.36) is unbounded:
  // |lap u| is capped at 4 d c_max / Delta^2 (c_max the largest relative speed to a neighbour),
  // above anything a resolved velocity field has (a regular lattice gives at most 2 d c_max / Delta^2).
  parallel_for(B{}, nf,
               ViscousCapKernel<Dim, Real>{ops.neighbours_view(), cloud_.velocity.data(), laplacian_flags.data(), delta_ * delta_,
                                           state_.viscous.data()});
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::viscous_term();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
