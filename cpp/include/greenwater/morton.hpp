// Space-filling-curve ordering of a point cloud (Morton / Z-order), for memory locality.
//
// Points close in space get close indices, so neighbour loops read nearby memory. The
// permutation is returned rather than applied, so callers keep users' point ids stable
// (apply it with PointCloud::reorder and keep the inverse for output).
#pragma once

#include <cstdint>
#include <vector>

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Interleaves the bits of integer cell coordinates (21 bits a coordinate in 3D, 32 in 2D).
GW_HOST_DEVICE inline std::uint64_t morton_code(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint64_t v) {
    v &= 0xffffffffull;
    v = (v | (v << 16)) & 0x0000ffff0000ffffull;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

GW_HOST_DEVICE inline std::uint64_t morton_code(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffffull;
    v = (v | (v << 32)) & 0x1f00000000ffffull;
    v = (v | (v << 16)) & 0x1f0000ff0000ffull;
    v = (v | (v << 8)) & 0x100f00f00f00f00full;
    v = (v | (v << 4)) & 0x10c30c30c30c30c3ull;
    v = (v | (v << 2)) & 0x1249249249249249ull;
    return v;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

/// Permutation `order` such that points[order[0]], points[order[1]], ... follow the Morton
/// curve through cells of size `cell_size` (ties kept in index order: deterministic).
template <int Dim, class Real>
std::vector<Index> morton_order(Span<const Vec<Dim, Real>> points, Real cell_size);

}  // namespace gw
