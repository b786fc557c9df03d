// Helpers shared by the solver's phase files (not part of the installed headers).
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "greenwater/solver/fluid_solver.hpp"

namespace gw::detail {

inline void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

/// a := a[keep]: the per-point arrays follow a reordering or a removal of the fluid points.
template <class T>
void compact(std::vector<T>& a, const std::vector<Index>& keep) {
  std::vector<T> b(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) b[k] = a[static_cast<std::size_t>(keep[k])];
  a.swap(b);
}

/// Adds the wall time since the last lap to a phase.
struct PhaseTimer {
  using Clock = std::chrono::steady_clock;
  std::array<double, static_cast<int>(Phase::count)>& times;
  Clock::time_point t0 = Clock::now();
  void lap(Phase p) {
    const auto t1 = Clock::now();
    times[static_cast<int>(p)] += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  }
};

}  // namespace gw::detail
