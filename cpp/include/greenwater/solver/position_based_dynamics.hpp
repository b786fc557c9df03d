// Position-based volume conservation, "position based fluids" (thesis §3.8.3, eqs. 3.92-3.98).
//
// Density rho_i = sum_j W(|x_ij| / h_P) with the Wendland C2 function (self included), rest
// density rho_rest of a Cartesian lattice of spacing Delta. Constraint (3.92)
// C_i = rho_i / (compression rho_rest) - 1, clamped at zero near a free surface: there points are
// only pushed apart, never pulled together, since a truncated neighbourhood reads as a density
// deficit. Points flagged in `two_sided` (no free surface within reach: confined flow, the bulk)
// have the full constraint: an expanded neighbourhood is pulled together as a compressed one is
// pushed apart (measured: it quiets a tank at rest, but slows a dam-break front; off by default). Jacobi iterations of (3.96)-(3.98); wall points are
// fixed neighbours (lambda_j = 0, they never move) whose weight is scaled by wall_weight so that
// a lattice whose first layer sits Delta/2 from a flat wall is exactly at rest density (the flood
// fill places it there, §4.2.1): without it the single row of wall points, closer than the
// missing mirror layer would be, keeps pushing the first layer off the wall.
// The neighbour lists are built once per call with a skin of 25 % over h_P.
#pragma once

#include <cstdint>
#include <vector>

#include "greenwater/parallel.hpp"
#include "greenwater/types.hpp"

namespace gw {

template <int Dim, class Real>
struct PbdSettings {
  Real radius = 0;        // h_P
  Real spacing = 0;       // Delta
  Real compression = 1;
  Real relaxation = 1e-5;  // eps_P in units of 1/Delta^2
  int iterations = 7;
  Real rest_density = 1;
  Real wall_weight = 1;
  Real max_step = 0;      // largest correction per iteration (0: Delta / 4)
  Real min_pair = 0;      // fluid pairs closer than this are pushed apart (0: none)
  const std::uint8_t* two_sided = nullptr;  // per fluid point: correct expansion too (nullptr: none)
  // Fixed points that stand for fluid and weigh 1 in the density (the far field's fluid beyond
  // an inlet, docs/decisions/035-the-far-fields-fluid-beyond-an-inlet.md): without them the points
  // next to the plane read a deficit and the corrections spread them across it.
  const Vec<Dim, Real>* fixed_fluid = nullptr;
  Index fixed_fluid_count = 0;
};

/// rho_rest: the lattice sum of W(|x| / h_P) over a Cartesian lattice of spacing Delta, self included.
template <int Dim, class Real>
Real pbd_rest_density(Real spacing, Real radius);

/// The wall-point weight described above, for a flat wall.
template <int Dim, class Real>
Real pbd_wall_weight(Real spacing, Real radius);

/// Corrects `fluid` positions in place; `walls` (and `s.fixed_fluid`) are fixed. Returns the density of each fluid
/// point at the final positions. The iterations run on backend B.
template <int Dim, class Real, class B = backend::OpenMP>
std::vector<Real> pbd_correct(std::vector<Vec<Dim, Real>>& fluid, const std::vector<Vec<Dim, Real>>& walls,
                              const PbdSettings<Dim, Real>& s);

}  // namespace gw
