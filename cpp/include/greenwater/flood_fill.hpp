// Flood fill of the initial fluid (thesis §4.2.1, figures 4.1 and 4.2): starting from flood
// points, the space bounded by the patches is filled with points of a Cartesian lattice of
// spacing Delta "until nearest boundaries are reached".
//
// The lattice is cell-centred in the bounding box: node k sits at lo + (k + 1/2) Delta, for
// k_a = 0 .. n_a - 1 with n_a = floor((hi_a - lo_a) / Delta) (up to round-off), so each point
// represents the Delta^d cell around it. Breadth-first from each flood point, a node is
// entered from a filled neighbour when
//   (a) the lattice edge between them touches no patch (solid or free surface; closed,
//       watertight segment tests through each patch's BVH), and
//   (b) it keeps the clearance from every solid patch: distance > (1/2 - 1/1000) Delta.
// Clearance rule and why: a fluid point's nearest wall is then about Delta/2 away, so the
// boundary point projected from it (§3.4.2) sits ~Delta/2 from its parent and never on top of
// it, and a wall on a cell face of the lattice (a box-aligned tank) keeps exactly its first layer
// of cells: an L x H tank gives (L/Delta)(H/Delta) points, the cells tiling the fluid. The 1/1000
// absorbs the round-off of lattice coordinates (a wall at exactly Delta/2 must not lose its
// layer). Free-surface patches get no clearance, only (a): the fill keeps the nodes whose cell
// centre lies on the fluid side (the midpoint rule), which conserves the volume of a free
// surface at any angle and, for one on a cell face, also ends Delta/2 from it. Gaps narrower than
// about Delta between solid walls are not entered.
//
// Flood points in the same region fill it once (region_of_flood_point says which region each
// flood point filled). A fill that reaches the bounding box means the flood point is not
// enclosed: std::invalid_argument naming the flood point and what to do. The output is
// deterministic (region after region, in order of the first flood point that reached each,
// nodes in lattice order, x fastest) for any thread count.
#pragma once

#include <array>
#include <vector>

#include "greenwater/geometry.hpp"

namespace gw {

template <int Dim, class Real>
struct FloodFillSettings {
  Real spacing = Real(0);         // Delta
  Vec<Dim, Real> lo, hi;          // bounding box of the lattice
  std::vector<Vec<Dim, Real>> flood_points;
};

template <int Dim, class Real>
struct FloodFillResult {
  std::vector<Vec<Dim, Real>> points;       // every region's points, region after region
  std::vector<Index> region_offsets{0};     // region r: points[region_offsets[r] .. region_offsets[r + 1])
  std::vector<Index> region_of_flood_point;  // the region each flood point filled
  Vec<Dim, Real> lattice_origin;            // node k is at lattice_origin + k Delta
  std::array<Index, Dim> lattice_dims;      // n_a

  Index regions() const { return static_cast<Index>(region_offsets.size()) - 1; }
};

/// Clearance of fluid points from solid patches, in units of Delta (see the rule above).
constexpr double flood_fill_clearance = 0.5 - 1e-3;

/// Fills the regions of the flood points, bounded by `patches` (their current transforms).
template <int Dim, class Real>
FloodFillResult<Dim, Real> flood_fill(Span<const Patch<Dim, Real>> patches, const FloodFillSettings<Dim, Real>& settings);

}  // namespace gw
