// Step 5 of §4.1: the neighbour lists of this step's cloud and the operators on it, on the
// solver's backend B (a type: not the string-selected make_operators).
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/operators_impl.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::build_operators() {
  state_.weighting = default_weighting(LaplacianVariant::sum);
  state_.operators = std::make_unique<BackendOperators<B, Dim, Real>>(cloud_.position, h_, state_.weighting.laplacian,
                                                                      backend_name(B{}));
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::build_operators();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
