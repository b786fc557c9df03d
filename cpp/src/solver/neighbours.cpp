// Step 5 of §4.1: the neighbour lists of this step's cloud and the operators on it.
#include "greenwater/solver/fluid_solver.hpp"

namespace gw {

template <int Dim, class Real>
void FluidSolver<Dim, Real>::build_operators() {
  state_.weighting = default_weighting(LaplacianVariant::sum);
  state_.operators = make_operators<Dim, Real>(cloud_.position, h_, state_.weighting.laplacian);
}

#define GW_INSTANTIATE(D, R) template void FluidSolver<D, R>::build_operators();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
