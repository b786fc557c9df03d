// The point cloud: structure of arrays, one array per property (ARCHITECTURE.md, Data).
//
// Fluid points persist across steps; boundary points (later issues) are regenerated every
// step and appended after the fluid points, so kernels run over one contiguous range.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// What a point is (thesis table 2.1 and §3.4-3.5).
enum class PointKind : std::uint8_t { fluid = 0, wall, free_slip_wall, inlet, open, free_surface };

template <int Dim, class Real>
struct PointCloud {
  using VecT = Vec<Dim, Real>;
  static constexpr int dim = Dim;

  std::vector<VecT> position;
  std::vector<VecT> velocity;
  std::vector<VecT> acceleration;           // current step
  std::vector<VecT> acceleration_previous;  // for BDF2/BDFA and the jerk-corrected advection
  std::vector<Real> pressure;
  std::vector<PointKind> kind;
  std::vector<Index> patch;   // boundary points: the geometry patch they lie on, else -1
  std::vector<VecT> normal;   // boundary points: outward unit normal, else zero
  std::vector<Index> parent;  // boundary points: the fluid point they were projected from, else -1

  Index size() const { return static_cast<Index>(position.size()); }

  void resize(Index n) {
    position.resize(n, VecT::Zero());
    velocity.resize(n, VecT::Zero());
    acceleration.resize(n, VecT::Zero());
    acceleration_previous.resize(n, VecT::Zero());
    pressure.resize(n, Real(0));
    kind.resize(n, PointKind::fluid);
    patch.resize(n, -1);
    normal.resize(n, VecT::Zero());
    parent.resize(n, -1);
  }

  /// Applies a permutation: new point k is old point order[k] (e.g. from morton_order).
  void reorder(const std::vector<Index>& order) {
    if (static_cast<Index>(order.size()) != size())
      throw std::invalid_argument("PointCloud::reorder: permutation has the wrong length");
    reorder_subset(order);
  }

  /// Keeps the points `keep` (indices into the cloud), in that order: new point k is old keep[k].
  void reorder_subset(const std::vector<Index>& keep) {
    permute(position, keep);
    permute(velocity, keep);
    permute(acceleration, keep);
    permute(acceleration_previous, keep);
    permute(pressure, keep);
    permute(kind, keep);
    permute(patch, keep);
    permute(normal, keep);
    permute(parent, keep);
  }

 private:
  template <class T>
  static void permute(std::vector<T>& a, const std::vector<Index>& order) {
    std::vector<T> b(a.size());
    for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[static_cast<std::size_t>(order[k])];
    a.swap(b);
  }
};

}  // namespace gw
