// The library owns neighbour traversal (STYLE.md, 4): kernels write the pair body only.
#pragma once

#include "greenwater/config.hpp"
#include "greenwater/neighbour_search.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Calls body(j, x_ij, r_ij) for every neighbour j of i, with x_ij = x_j - x_i, r_ij = ||x_ij||.
template <int Dim, class Real, class Body>
GW_HOST_DEVICE inline void for_each_neighbour(const NeighbourView& nb, const Vec<Dim, Real>* x, Index i,
                                              const Vec<Dim, Real>& xi, Body&& body) {
  const Index end = nb.offsets[i + 1];
  for (Index k = nb.offsets[i]; k < end; ++k) {
    const Index j = nb.indices[k];
    const Vec<Dim, Real> xij = x[j] - xi;
    body(j, xij, xij.norm());
  }
}

/// Calls body(j, x_ij, r_ij, w_ij) for every neighbour j of i, with w_ij the pair's weight W(r_ij / h):
/// weight[k] of the list entry k where the stencil cached it (weight not null), else K::w(r_ij / h).
/// Bitwise the same either way; the cache saves the weight's evaluation (for (5.6) a fifth root,
/// most of a gradient's cost) in every operator after the stencil's own pass.
template <int Dim, class Real, class K, class Body>
GW_HOST_DEVICE inline void for_each_weighted_neighbour(const NeighbourView& nb, const Vec<Dim, Real>* x, Index i,
                                                       const Vec<Dim, Real>& xi, const Real* weight, Real inv_radius,
                                                       Body&& body) {
  const Index end = nb.offsets[i + 1];
  // two loops, not a select per pair: with `weight ? weight[k] : K::w(...)` the compiler evaluates
  // W on every pair anyway (the spiked gradient 0.8 -> 2.2 ms at 20k points)
  if (weight) {
    for (Index k = nb.offsets[i]; k < end; ++k) {
      const Index j = nb.indices[k];
      const Vec<Dim, Real> xij = x[j] - xi;
      body(j, xij, xij.norm(), weight[k]);
    }
  } else {
    for (Index k = nb.offsets[i]; k < end; ++k) {
      const Index j = nb.indices[k];
      const Vec<Dim, Real> xij = x[j] - xi;
      const Real r = xij.norm();
      body(j, xij, r, K::w(r * inv_radius));
    }
  }
}

/// Calls body(k, j) for every neighbour j of i, k its entry in the lists: for pair bodies that
/// need no geometry, or that keep per-entry data (aligned with the lists) of their own.
template <class Body>
GW_HOST_DEVICE inline void for_each_neighbour_index(const NeighbourView& nb, Index i, Body&& body) {
  const Index end = nb.offsets[i + 1];
  for (Index k = nb.offsets[i]; k < end; ++k) body(k, nb.indices[k]);
}

}  // namespace gw
