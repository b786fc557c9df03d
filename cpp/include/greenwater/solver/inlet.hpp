// Inlet boundaries (thesis §3.9.2): a planar solid patch through which a far-field solution
// (a wave, a current) flows into the domain. Its boundary points carry the far field's velocity
// (the Dirichlet condition (2.26)) and acceleration (the pressure's Neumann row (2.30) then holds
// the far field's pressure gradient; for a current or a wave's vertical section it is the zero
// normal gradient of (2.28) plus the flow's own acceleration). Points that leave through it are
// removed (more than Delta/2 behind it, or at once when they are free-surface or lone points);
// new fluid points enter through it.
//
// Where points enter: the patch is covered by lanes, one per lattice site of spacing Delta on its
// plane, in phase with the fluid points next to it at the start. Each lane holds its next
// candidate point, s behind the plane (0 < s <= Delta); the candidate moves with the far field's
// normal velocity, and once it has crossed the plane it becomes a fluid point (if it lies below
// the far field's surface, at most Delta above the fluid next to it, and no fluid point is within
// Delta / 2 of it) and the lane's next
// candidate starts Delta behind it. The volume the new points hold is evened out by the
// position-based volume conservation (§3.8.3), as the thesis does. In outflow the candidate
// falls back to at most Delta behind the plane (the fluid that leaves is discarded).
//
// The inlet keeps a ledger: the far field's flux through the submerged lanes, in points
// (sum of u_n dt / Delta), against the points it made less the points removed behind it. The
// lanes alone lose fluid (measured: 1.5 % of the wave tank's points over 24 s,
// docs/decisions/033-inlet-ledger.md): the position corrections spread the fluid next to the plane, the part spread
// behind it is removed, and nothing brings it back. Where the ledger is a whole point short (less
// the inflow the lanes' candidates hold and will make, (Delta - s) / Delta each), a
// point is made on a submerged lane's site just inside the plane where no fluid point is within
// Delta / 2, as for the lanes' own points: the position corrections spread the fluid so that no wider gap
// opens next to the plane (measured). Where the ledger is a whole point ahead, the lanes' new points
// are withheld until it is not: the inlet's net volume is the far field's flux, both ways.
// The PBD density sees the far field's fluid behind the plane (FluidSolver::inflow_beyond), so
// the points next to it read no deficit (docs/decisions/035-the-far-fields-fluid-beyond-an-inlet.md).
#pragma once

#include <memory>
#include <vector>

#include "greenwater/types.hpp"

namespace gw::waves {
class WaveField;
}

namespace gw {

template <int Dim>
struct Inlet {
  Index patch = -1;                                // the solid patch (index into the solver's list)
  std::shared_ptr<const waves::WaveField> field;   // the far field; null: still water (u = 0, eta = 0)
  Vec<Dim, double> field_origin = Vec<Dim, double>::Zero();  // the case point that is the field's origin
  Vec<Dim, double> normal = Vec<Dim, double>::Zero();        // the plane's normal into the fluid
  std::vector<Vec<Dim, double>> lanes;             // lattice sites on the plane
  std::vector<double> behind;                      // per lane: how far behind the plane its candidate is
  Index created = 0;                               // fluid points made so far
  Index removed = 0;                               // fluid points removed behind it so far
  Index withheld = 0;                              // lane points not made because the ledger was ahead
  double flux = 0;                                 // the far field's inflow so far, in points (the ledger)
  std::size_t next_lane = 0;                       // where the ledger's next search for room starts
};

}  // namespace gw
