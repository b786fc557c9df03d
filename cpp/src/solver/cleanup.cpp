// Step 15 of §4.1: points that left the domain, or whose state is not finite, are removed.
#include "greenwater/solver/fluid_solver.hpp"

#include "greenwater/kernels/neighbour_loop.hpp"
#include "greenwater/operators_impl.hpp"
#include "solver_internal.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

using detail::compact;

/// Step 15 of §4.1: points outside the domain box, behind an open boundary (§3.9.3: on the side
/// its normal points to, within 3 Delta of it) or more than Delta/2 behind an inlet (§3.9.2), or
/// with non-finite state, are removed.
template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::remove_outside() {
  std::vector<std::uint8_t> behind(static_cast<std::size_t>(n_fluid_), 0);
  std::vector<Index> removed_by(patches_.size(), 0);  // per patch, for the inlets' ledgers
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    if (!walls_[p].crossable()) continue;
    std::vector<ClosestPoint<Dim, Real>> c(static_cast<std::size_t>(n_fluid_));
    closest_points(patches_[p], Span<const VecT>{cloud_.position.data(), n_fluid_},
                   Span<ClosestPoint<Dim, Real>>{c.data(), n_fluid_}, Real(3) * delta_);
    // an inlet keeps the points within Delta/2 behind it: the points it makes start on its plane,
    // and the volume conservation may push one back a little
    // (but not a free-surface point or one with fewer than two fluid neighbours within 1.5 Delta:
    // alone behind the inlet, with only its own boundary point near, its pressure row came out at
    // 80 kPa and launched it, docs/decisions/030-inlets.md)
    const Real margin = walls_[p].inlet ? Real(0.5) * delta_ : Real(0);
    const NeighbourView nb = state_.operators->neighbours_view();
    const Real close2 = Real(2.25) * delta_ * delta_;
    for (Index i = 0; i < n_fluid_; ++i) {
      const auto& ci = c[static_cast<std::size_t>(i)];
      if (behind[i] || !ci.found() || !(ci.signed_distance > 0)) continue;
      bool out = ci.signed_distance > margin || (i < static_cast<Index>(free_surface_.size()) && free_surface_[i]);
      if (!out) {
        int near = 0;
        if (i < nb.rows)
          for_each_neighbour_index(nb, i, [&](Index, Index j) {
            if (j < n_fluid_ && j != i && (cloud_.position[j] - cloud_.position[i]).squaredNorm() < close2) ++near;
          });
        out = near < 2;
      }
      if (out) {
        behind[i] = 1;
        ++removed_by[p];
      }
    }
  }
  for (auto& in : inlets_) in.removed += removed_by[static_cast<std::size_t>(in.patch)];
  std::vector<Index> keep;
  keep.reserve(static_cast<std::size_t>(n_fluid_));
  for (Index i = 0; i < n_fluid_; ++i) {
    const VecT& x = cloud_.position[i];
    bool ok = x.allFinite() && cloud_.velocity[i].allFinite() && !behind[i];
    if (ok && settings_.has_domain)
      for (int a = 0; a < Dim; ++a) ok &= x[a] >= Real(settings_.domain_lo[a]) && x[a] <= Real(settings_.domain_hi[a]);
    if (ok) keep.push_back(i);
  }
  const Index removed = n_fluid_ - static_cast<Index>(keep.size());
  if (removed == 0) return 0;
  std::vector<Index> all(keep);
  for (Index b = n_fluid_; b < cloud_.size(); ++b) all.push_back(b);
  cloud_.reorder_subset(all);
  compact(velocity_previous_, keep);
  compact(density_, keep);
  compact(free_surface_, keep);
  compact(free_surface_normal_, keep);
  n_fluid_ = static_cast<Index>(keep.size());
  removed_total_ += removed;
  return removed;
}

#define GW_INSTANTIATE(D, R) template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::remove_outside();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
