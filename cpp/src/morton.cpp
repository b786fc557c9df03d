// Morton (Z-order) permutation of a point cloud; see morton.hpp.
#include "greenwater/morton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "greenwater/parallel.hpp"

namespace gw {

template <int Dim, class Real>
std::vector<Index> morton_order(Span<const Vec<Dim, Real>> points, Real cell_size) {
  if (!(cell_size > Real(0))) throw std::invalid_argument("morton_order: cell size must be positive");
  const Index n = points.size;
  Vec<Dim, Real> lo = Vec<Dim, Real>::Constant(std::numeric_limits<Real>::max());
  for (Index i = 0; i < n; ++i) lo = lo.cwiseMin(points[i]);
  const double max_coord = Dim == 2 ? 4294967295.0 : 2097151.0;
  std::vector<std::pair<std::uint64_t, Index>> keys(static_cast<std::size_t>(n));
  parallel_for(backend::OpenMP{}, n, [&](Index i) {
    std::uint32_t c[3] = {0, 0, 0};
    for (int k = 0; k < Dim; ++k) {
      const double t = std::floor((double(points[i][k]) - double(lo[k])) / double(cell_size));
      c[k] = static_cast<std::uint32_t>(std::clamp(t, 0.0, max_coord));
    }
    const std::uint64_t code = Dim == 2 ? morton_code(c[0], c[1]) : morton_code(c[0], c[1], c[2]);
    keys[static_cast<std::size_t>(i)] = {code, i};
  });
  std::sort(keys.begin(), keys.end());  // (code, index): ties in index order
  std::vector<Index> order(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) order[k] = keys[k].second;
  return order;
}

#define GW_INSTANTIATE(D, R) template std::vector<Index> morton_order<D, R>(Span<const Vec<D, R>>, R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
