// Host build of the flat bounding-volume hierarchy (thesis §4.2.3); see bvh.hpp.
#include "greenwater/bvh.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace gw {

namespace {

template <int Dim, class Real>
struct Builder {
  Span<const Vec<Dim, Real>> lo, hi;
  int leaf_size;
  std::vector<BvhNode<Dim, Real>>& nodes;
  std::vector<Index>& order;
  int depth = 0;

  // Returns the index of the node built over order[begin, end); depth-first layout.
  Index build(Index begin, Index end, int level) {
    depth = std::max(depth, level);
    if (level > bvh_max_depth) throw std::logic_error("BVH build: tree deeper than bvh_max_depth");
    const Index node = static_cast<Index>(nodes.size());
    nodes.emplace_back();
    Vec<Dim, Real> blo = lo[order[begin]], bhi = hi[order[begin]];
    Vec<Dim, Real> clo = blo + bhi, chi = clo;  // centroid bounds (times 2)
    for (Index k = begin + 1; k < end; ++k) {
      const Index p = order[k];
      blo = blo.cwiseMin(lo[p]);
      bhi = bhi.cwiseMax(hi[p]);
      const Vec<Dim, Real> c = lo[p] + hi[p];
      clo = clo.cwiseMin(c);
      chi = chi.cwiseMax(c);
    }
    nodes[node].lo = blo;
    nodes[node].hi = bhi;
    if (end - begin <= leaf_size) {
      nodes[node].first = begin;
      nodes[node].count = end - begin;
      return node;
    }
    int axis = 0;
    for (int k = 1; k < Dim; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    // Median split; (centroid, id) is a total order, so the tree does not depend on the
    // implementation of nth_element.
    const Index mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](Index a, Index b) {
      const Real ca = lo[a][axis] + hi[a][axis], cb = lo[b][axis] + hi[b][axis];
      return ca < cb || (ca == cb && a < b);
    });
    build(begin, mid, level + 1);  // left child = node + 1
    const Index right = build(mid, end, level + 1);
    nodes[node].first = right;
    nodes[node].count = 0;
    return node;
  }
};

}  // namespace

template <int Dim, class Real>
Bvh<Dim, Real>::Bvh(Span<const Vec<Dim, Real>> lo, Span<const Vec<Dim, Real>> hi, int leaf_size) {
  if (lo.size != hi.size) throw std::invalid_argument("BVH build: lo and hi bounds differ in length");
  if (leaf_size < 1) throw std::invalid_argument("BVH build: leaf size must be at least 1");
  const Index n = lo.size;
  order_.resize(static_cast<std::size_t>(n));
  std::iota(order_.begin(), order_.end(), Index(0));
  if (n == 0) return;
  nodes_.reserve(static_cast<std::size_t>(2 * (n / leaf_size + 1)));
  Builder<Dim, Real> b{lo, hi, leaf_size, nodes_, order_};
  b.build(0, n, 1);
  depth_ = b.depth;
}

#define GW_INSTANTIATE(D, R) template class Bvh<D, R>;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
