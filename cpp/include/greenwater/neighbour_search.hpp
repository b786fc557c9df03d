// Neighbour search on a uniform background grid (thesis §4.2.2, appendix E).
//
// The thesis inserts points into per-cell linked lists with atomic exchange; the order of
// such lists depends on thread timing. Here points are binned by a stable counting sort
// on their cell id instead, so every cell lists its points in increasing index order and
// the CSR neighbour lists come out identical, in the same order, for any thread count.
//
// A neighbour j of point i satisfies ||x_j - x_i|| < radius and j != i (the compact sphere
// of the weighting function, W = 0 for r >= h).
#pragma once

#include <array>
#include <vector>

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Neighbour lists in compressed sparse row form: the neighbours of i are
/// indices[offsets[i]] ... indices[offsets[i + 1] - 1].
struct NeighbourLists {
  std::vector<Index> offsets{0};
  std::vector<Index> indices;

  Index rows() const { return static_cast<Index>(offsets.size()) - 1; }
  Index count(Index i) const { return offsets[i + 1] - offsets[i]; }
  std::int64_t entries() const { return static_cast<std::int64_t>(indices.size()); }
};

/// Read-only view of CSR lists for kernels (host or device pointers).
struct NeighbourView {
  const Index* offsets = nullptr;
  const Index* indices = nullptr;
  Index rows = 0;
};

inline NeighbourView view(const NeighbourLists& l) { return {l.offsets.data(), l.indices.data(), l.rows()}; }

/// Uniform grid over the bounding box of a point set, points binned by cell in index order.
template <int Dim, class Real>
class CellGrid {
 public:
  /// Builds the grid with cells of at least `cell_size`; the cell size grows if the bounding
  /// box would otherwise need more than `max_cells` cells (a far outlier must not exhaust memory).
  CellGrid(Span<const Vec<Dim, Real>> points, Real cell_size, std::int64_t max_cells = -1);

  Real cell_size() const { return cell_size_; }
  const std::array<Index, Dim>& dims() const { return dims_; }
  std::int64_t cells() const { return static_cast<std::int64_t>(cell_start_.size()) - 1; }

  /// Integer cell coordinates of a location, clamped to the grid.
  std::array<Index, Dim> cell_of(const Vec<Dim, Real>& x) const;
  std::int64_t linear(const std::array<Index, Dim>& c) const;

  /// The block of cells [lo, hi] (inclusive, clipped to the grid) that holds every grid point
  /// within `radius` of x; returns false if the block is empty (x is far outside the grid).
  bool cell_range(const Vec<Dim, Real>& x, Real radius, std::array<Index, Dim>& lo, std::array<Index, Dim>& hi) const;

  /// Calls visit(j) for every point j != self within `radius` of x, in a fixed order
  /// (cells in lexicographic order, points of a cell in index order).
  template <class Visit>
  void for_each_within(Span<const Vec<Dim, Real>> points, const Vec<Dim, Real>& x, Real radius, Index self,
                       Visit&& visit) const {
    std::array<Index, Dim> lo, hi;
    if (!cell_range(x, radius, lo, hi)) return;
    const Real r2 = radius * radius;
    std::array<Index, Dim> c = lo;
    for (;;) {
      const std::int64_t id = linear(c);
      for (const Index* p = begin(id); p != end(id); ++p) {
        const Index j = *p;
        if (j != self && (points[j] - x).squaredNorm() < r2) visit(j);
      }
      int k = 0;  // odometer increment over the block, x fastest
      while (k < Dim && ++c[k] > hi[k]) {
        c[k] = lo[k];
        ++k;
      }
      if (k == Dim) break;
    }
  }

  /// Points of cell `c` (linear id), in increasing index order.
  const Index* begin(std::int64_t c) const { return sorted_.data() + cell_start_[c]; }
  const Index* end(std::int64_t c) const { return sorted_.data() + cell_start_[c + 1]; }

 private:
  Vec<Dim, Real> origin_;
  Real cell_size_;
  std::array<Index, Dim> dims_;
  std::vector<Index> cell_start_;  // ncells + 1
  std::vector<Index> sorted_;      // point ids grouped by cell
};

/// CSR lists of every point's neighbours within `radius` in the same cloud (self excluded).
template <int Dim, class Real>
NeighbourLists find_neighbours(Span<const Vec<Dim, Real>> points, Real radius);

/// CSR lists of the cloud points within `radius` of each query location (no exclusion):
/// used to interpolate at arbitrary locations (3.4).
template <int Dim, class Real>
NeighbourLists find_neighbours_at(Span<const Vec<Dim, Real>> points, Span<const Vec<Dim, Real>> queries,
                                  Real radius);

/// O(N^2) reference, for tests only.
template <int Dim, class Real>
NeighbourLists find_neighbours_brute_force(Span<const Vec<Dim, Real>> points, Real radius);

}  // namespace gw
