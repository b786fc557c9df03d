// Uniform-grid neighbour search (thesis §4.2.2, appendix E); see neighbour_search.hpp.
#include "greenwater/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "greenwater/parallel.hpp"

namespace gw {

template <int Dim, class Real>
CellGrid<Dim, Real>::CellGrid(Span<const Vec<Dim, Real>> points, Real cell_size, std::int64_t max_cells) {
  if (!(cell_size > Real(0))) throw std::invalid_argument("CellGrid: cell size must be positive");
  const Index n = points.size;
  Vec<Dim, Real> lo = Vec<Dim, Real>::Constant(std::numeric_limits<Real>::max());
  Vec<Dim, Real> hi = Vec<Dim, Real>::Constant(std::numeric_limits<Real>::lowest());
  for (Index i = 0; i < n; ++i) {
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  if (n == 0) lo = hi = Vec<Dim, Real>::Zero();
  if (max_cells <= 0) max_cells = std::max<std::int64_t>(8 * std::int64_t(n), std::int64_t(1) << 16);
  // Grow the cells until the grid fits in max_cells (a sparse cloud with far outliers).
  std::int64_t ncells = 0;
  for (;;) {
    ncells = 1;
    for (int k = 0; k < Dim; ++k) {
      const double extent = double(hi[k]) - double(lo[k]);
      const double d = std::floor(extent / double(cell_size)) + 1.0;
      dims_[k] = static_cast<Index>(std::min(d, double(max_cells) + 1.0));
      ncells *= dims_[k];
      if (ncells > max_cells) break;
    }
    if (ncells <= max_cells) break;
    cell_size *= Real(2);
  }
  origin_ = lo;
  cell_size_ = cell_size;

  // Stable counting sort of the points by cell: each cell lists its points in index order.
  std::vector<std::int64_t> cell(static_cast<std::size_t>(n));
  parallel_for(backend::OpenMP{}, n, [&](Index i) { cell[i] = linear(cell_of(points[i])); });
  cell_start_.assign(static_cast<std::size_t>(ncells) + 1, 0);
  for (Index i = 0; i < n; ++i) ++cell_start_[static_cast<std::size_t>(cell[i]) + 1];
  for (std::int64_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(static_cast<std::size_t>(n));
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (Index i = 0; i < n; ++i) sorted_[fill[static_cast<std::size_t>(cell[i])]++] = i;
}

template <int Dim, class Real>
std::array<Index, Dim> CellGrid<Dim, Real>::cell_of(const Vec<Dim, Real>& x) const {
  std::array<Index, Dim> c;
  for (int k = 0; k < Dim; ++k) {
    const double t = std::floor((double(x[k]) - double(origin_[k])) / double(cell_size_));
    c[k] = static_cast<Index>(std::clamp(t, 0.0, double(dims_[k] - 1)));
  }
  return c;
}

template <int Dim, class Real>
std::int64_t CellGrid<Dim, Real>::linear(const std::array<Index, Dim>& c) const {
  std::int64_t id = c[Dim - 1];
  for (int k = Dim - 2; k >= 0; --k) id = id * dims_[k] + c[k];
  return id;
}

template <int Dim, class Real>
bool CellGrid<Dim, Real>::cell_range(const Vec<Dim, Real>& x, Real radius, std::array<Index, Dim>& lo,
                                     std::array<Index, Dim>& hi) const {
  for (int k = 0; k < Dim; ++k) {
    const double a = std::floor((double(x[k]) - double(radius) - double(origin_[k])) / double(cell_size_));
    const double b = std::floor((double(x[k]) + double(radius) - double(origin_[k])) / double(cell_size_));
    if (!(b >= 0.0) || !(a <= double(dims_[k] - 1))) return false;  // also rejects NaN
    lo[k] = static_cast<Index>(std::max(a, 0.0));
    hi[k] = static_cast<Index>(std::min(b, double(dims_[k] - 1)));
  }
  return true;
}

namespace {

/// Two passes over the query locations (count, then fill) so the CSR arrays are written in
/// place; each row is produced by one thread in the grid's fixed order: deterministic.
template <int Dim, class Real>
NeighbourLists build_lists(const CellGrid<Dim, Real>& grid, Span<const Vec<Dim, Real>> points,
                           Span<const Vec<Dim, Real>> queries, Real radius, bool exclude_self) {
  const Index nq = queries.size;
  NeighbourLists lists;
  lists.offsets.assign(static_cast<std::size_t>(nq) + 1, 0);
  parallel_for(backend::OpenMP{}, nq, [&](Index i) {
    Index count = 0;
    grid.for_each_within(points, queries[i], radius, exclude_self ? i : Index(-1), [&](Index) { ++count; });
    lists.offsets[static_cast<std::size_t>(i) + 1] = count;
  });
  for (Index i = 0; i < nq; ++i) {
    const std::int64_t next = std::int64_t(lists.offsets[i]) + lists.offsets[i + 1];
    if (next > std::numeric_limits<Index>::max())
      throw std::length_error("neighbour lists exceed 2^31 entries: reduce the radius or split the cloud");
    lists.offsets[i + 1] = static_cast<Index>(next);
  }
  lists.indices.resize(static_cast<std::size_t>(lists.offsets[nq]));
  parallel_for(backend::OpenMP{}, nq, [&](Index i) {
    Index* out = lists.indices.data() + lists.offsets[i];
    grid.for_each_within(points, queries[i], radius, exclude_self ? i : Index(-1), [&](Index j) { *out++ = j; });
  });
  return lists;
}

template <int Dim, class Real>
void check_radius(Real radius) {
  if (!(radius > Real(0)) || !std::isfinite(double(radius)))
    throw std::invalid_argument("neighbour search: radius must be positive and finite");
}

}  // namespace

template <int Dim, class Real>
NeighbourLists find_neighbours(Span<const Vec<Dim, Real>> points, Real radius) {
  check_radius<Dim>(radius);
  const CellGrid<Dim, Real> grid(points, radius);
  return build_lists(grid, points, points, radius, true);
}

template <int Dim, class Real>
NeighbourLists find_neighbours_at(Span<const Vec<Dim, Real>> points, Span<const Vec<Dim, Real>> queries, Real radius) {
  check_radius<Dim>(radius);
  const CellGrid<Dim, Real> grid(points, radius);
  return build_lists(grid, points, queries, radius, false);
}

template <int Dim, class Real>
NeighbourLists find_neighbours_brute_force(Span<const Vec<Dim, Real>> points, Real radius) {
  NeighbourLists lists;
  const Real r2 = radius * radius;
  for (Index i = 0; i < points.size; ++i) {
    for (Index j = 0; j < points.size; ++j)
      if (j != i && (points[j] - points[i]).squaredNorm() < r2) lists.indices.push_back(j);
    lists.offsets.push_back(static_cast<Index>(lists.indices.size()));
  }
  return lists;
}

#define GW_INSTANTIATE(D, R)                                                                                   \
  template class CellGrid<D, R>;                                                                               \
  template NeighbourLists find_neighbours<D, R>(Span<const Vec<D, R>>, R);                                     \
  template NeighbourLists find_neighbours_at<D, R>(Span<const Vec<D, R>>, Span<const Vec<D, R>>, R);           \
  template NeighbourLists find_neighbours_brute_force<D, R>(Span<const Vec<D, R>>, R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
