// Host build of the flat bounding-volume hierarchy (thesis §4.2.3); see bvh.hpp.
#include "greenwater/bvh.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace gw {

namespace {

constexpr int sah_bins = 16;
constexpr int sah_levels = 24;  // deeper levels split at the median: depth <= 24 + log2(n)

template <int Dim, class Real>
struct Builder {
  Span<const Vec<Dim, Real>> lo, hi;
  int leaf_size;
  std::vector<BvhNode<Dim, Real>>& nodes;
  std::vector<Index>& order;
  int depth = 0;

  static Real area(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi) {
    const Vec<Dim, Real> e = hi - lo;
    if constexpr (Dim == 2)
      return e[0] + e[1];
    else
      return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
  }

  Real centroid(Index p, int axis) const { return lo[p][axis] + hi[p][axis]; }  // times 2

  // Median split along the widest centroid axis; (centroid, id) is a total order, so the tree
  // does not depend on the implementation of nth_element.
  Index median_split(Index begin, Index end, const Vec<Dim, Real>& clo, const Vec<Dim, Real>& chi) {
    int axis = 0;
    for (int k = 1; k < Dim; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    const Index mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](Index a, Index b) {
      const Real ca = centroid(a, axis), cb = centroid(b, axis);
      return ca < cb || (ca == cb && a < b);
    });
    return mid;
  }

  // Binned surface-area heuristic (Wald, 2007): of sah_bins - 1 planes per axis, the one that
  // minimises area(left) n_left + area(right) n_right; a stable partition keeps it deterministic.
  // Returns -1 if no plane separates the centroids.
  Index sah_split(Index begin, Index end, const Vec<Dim, Real>& clo, const Vec<Dim, Real>& chi) {
    const Vec<Dim, Real> empty_lo = Vec<Dim, Real>::Constant(std::numeric_limits<Real>::max());
    const Vec<Dim, Real> empty_hi = Vec<Dim, Real>::Constant(std::numeric_limits<Real>::lowest());
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_bin = 0;
    for (int axis = 0; axis < Dim; ++axis) {
      const double extent = double(chi[axis]) - double(clo[axis]);
      if (!(extent > 0)) continue;
      Index count[sah_bins] = {};
      Vec<Dim, Real> blo[sah_bins], bhi[sah_bins];
      for (int b = 0; b < sah_bins; ++b) blo[b] = empty_lo, bhi[b] = empty_hi;
      for (Index k = begin; k < end; ++k) {
        const Index p = order[k];
        const int b = bin_of(p, axis, clo[axis], extent);
        ++count[b];
        blo[b] = blo[b].cwiseMin(lo[p]);
        bhi[b] = bhi[b].cwiseMax(hi[p]);
      }
      // Sweep from the right, then from the left: the plane after bin b splits [0, b] | [b+1, ...).
      double right_cost[sah_bins] = {};
      Vec<Dim, Real> rlo = empty_lo, rhi = empty_hi;
      Index n = 0;
      for (int b = sah_bins - 1; b > 0; --b) {
        rlo = rlo.cwiseMin(blo[b]), rhi = rhi.cwiseMax(bhi[b]), n += count[b];
        right_cost[b] = n ? double(area(rlo, rhi)) * n : -1.0;
      }
      Vec<Dim, Real> llo = empty_lo, lhi = empty_hi;
      n = 0;
      for (int b = 0; b + 1 < sah_bins; ++b) {
        llo = llo.cwiseMin(blo[b]), lhi = lhi.cwiseMax(bhi[b]), n += count[b];
        if (n == 0 || right_cost[b + 1] < 0) continue;  // one side empty
        const double cost = double(area(llo, lhi)) * n + right_cost[b + 1];
        if (cost < best_cost) best_cost = cost, best_axis = axis, best_bin = b;
      }
    }
    if (best_axis < 0) return -1;
    const double extent = double(chi[best_axis]) - double(clo[best_axis]);
    const auto mid = std::stable_partition(order.begin() + begin, order.begin() + end, [&](Index p) {
      return bin_of(p, best_axis, clo[best_axis], extent) <= best_bin;
    });
    return static_cast<Index>(mid - order.begin());
  }

  int bin_of(Index p, int axis, Real cmin, double extent) const {
    const int b = static_cast<int>(sah_bins * ((double(centroid(p, axis)) - double(cmin)) / extent));
    return b < 0 ? 0 : (b >= sah_bins ? sah_bins - 1 : b);
  }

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
    const Index mid = level < sah_levels ? sah_split(begin, end, clo, chi) : -1;
    const Index split = mid > begin && mid < end ? mid : median_split(begin, end, clo, chi);
    build(begin, split, level + 1);  // left child = node + 1
    const Index right = build(split, end, level + 1);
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
