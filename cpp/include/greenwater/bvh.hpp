// A bounding-volume hierarchy of axis-aligned boxes over the primitives of a boundary patch
// (thesis §4.2.3, figure 4.4: "a static tree-like structure where each cell points to the
// first element inside it").
//
// Built once on the host, in body coordinates (a rigid motion never rebuilds it), and stored
// as two flat arrays so the same stack-based traversal runs on the host and, later, on a GPU:
//   nodes[]  depth-first: an interior node's left child is the next node, its right child is
//            nodes[i].first; a leaf (count > 0) holds primitives order[first .. first + count).
//   order[]  primitive ids grouped by leaf.
// The build splits by the binned surface-area heuristic (Wald 2007), below 24 levels by the
// median of the widest centroid axis (so depth <= 24 + log2 n), with stable partitions and
// ties broken by primitive id: the tree depends only on the geometry, never on thread timing.
#pragma once

#include <vector>

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

template <int Dim, class Real>
struct BvhNode {
  Vec<Dim, Real> lo, hi;  // bounds of every primitive below this node
  Index first = 0;        // leaf: first entry in order[]; interior: index of the right child
  Index count = 0;        // leaf: number of primitives (> 0); interior: 0
};

/// The longest root-to-leaf path a traversal may meet; the build refuses deeper trees.
constexpr int bvh_max_depth = 60;

/// Read-only view of a BVH for kernels (host or device pointers).
template <int Dim, class Real>
struct BvhView {
  const BvhNode<Dim, Real>* nodes = nullptr;
  const Index* order = nullptr;
  Index node_count = 0;
};

/// Squared distance from x to the box [lo, hi] (0 inside): a lower bound of the squared distance
/// to anything inside the box.
template <int Dim, class Real>
GW_HOST_DEVICE inline Real box_distance2(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, const Vec<Dim, Real>& x) {
  Real d2(0);
  for (int k = 0; k < Dim; ++k) {
    const Real below = lo[k] - x[k];
    const Real above = x[k] - hi[k];
    const Real d = below > Real(0) ? below : (above > Real(0) ? above : Real(0));
    d2 += d * d;
  }
  return d2;
}

/// Whether the closed boxes [alo, ahi] and [blo, bhi] share a point.
template <int Dim, class Real>
GW_HOST_DEVICE inline bool boxes_overlap(const Vec<Dim, Real>& alo, const Vec<Dim, Real>& ahi, const Vec<Dim, Real>& blo,
                                         const Vec<Dim, Real>& bhi) {
  for (int k = 0; k < Dim; ++k)
    if (ahi[k] < blo[k] || bhi[k] < alo[k]) return false;
  return true;
}

template <int Dim, class Real>
class Bvh {
 public:
  Bvh() = default;
  /// Builds the tree over primitives with bounds [lo[p], hi[p]], at most `leaf_size` per leaf.
  Bvh(Span<const Vec<Dim, Real>> lo, Span<const Vec<Dim, Real>> hi, int leaf_size = 4);

  const std::vector<BvhNode<Dim, Real>>& nodes() const { return nodes_; }
  const std::vector<Index>& order() const { return order_; }
  /// Number of nodes on the longest root-to-leaf path (1 for a single leaf).
  int depth() const { return depth_; }

  BvhView<Dim, Real> view() const { return {nodes_.data(), order_.data(), static_cast<Index>(nodes_.size())}; }

 private:
  std::vector<BvhNode<Dim, Real>> nodes_;
  std::vector<Index> order_;
  int depth_ = 0;
};

}  // namespace gw
