// Choi & Yoon's internal wavemaker (thesis appendix I, momentum_source.hpp): after the momentum
// step every fluid point within a source's width gets u += dt s(x, t + dt/2), and s joins its
// acceleration. The source is a host function of time, so this phase runs on the host.
#include <stdexcept>

#include "greenwater/parallel.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::add_momentum_source(MomentumSource<Dim> source) {
  const std::string what = "momentum source '" + source.name + "': ";
  if (!(source.width > 0) || !std::isfinite(source.width)) throw std::invalid_argument(what + "width must be > 0 (m)");
  if (std::abs(source.direction[Dim - 1]) > 1e-12 || std::abs(source.direction.norm() - 1) > 1e-9)
    throw std::invalid_argument(what + "direction must be a horizontal unit vector");
  if (source.amplitude.size() != source.omega.size() || source.phase.size() != source.omega.size())
    throw std::invalid_argument(what + "amplitude, omega and phase need one entry per component");
  for (double w : source.omega)
    if (!(w > 0)) throw std::invalid_argument(what + "every omega must be > 0 (rad/s)");
  momentum_sources_.push_back(std::move(source));
  return static_cast<Index>(momentum_sources_.size()) - 1;
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::apply_momentum_sources(Real dt) {
  const double t = time_ + 0.5 * double(dt);
  for (const MomentumSource<Dim>& src : momentum_sources_) {
    parallel_for(backend::OpenMP{}, n_fluid_, [&](Index i) {
      const double xi = (cloud_.position[i].template cast<double>() - src.centre).dot(src.direction);
      const double s = src.strength(xi, t);
      if (s == 0.0) return;
      const VecT a = (Real(s) * src.direction.template cast<Real>()).eval();
      cloud_.velocity[i] += dt * a;
      cloud_.acceleration[i] += a;
    });
  }
}

#define GW_INSTANTIATE(D, R)                                                                            \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::add_momentum_source(MomentumSource<D>); \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::apply_momentum_sources(R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
