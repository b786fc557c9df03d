// Relaxation zones (thesis §3.9.4): boxes, or bands along a patch, in which the computed flow is
// blended with a target, f = alpha_R f_computed + (1 - alpha_R) f_target (3.101), alpha_R falling
// from 1 at the zone's inner face to 0 at its outer face (x_R = 1 at the physical boundary) by the
// exponential (3.102), the spiky (3.103) or a bell-shaped weighting.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "greenwater/types.hpp"

namespace gw::waves {
class WaveField;  // greenwater/waves/wave_field.hpp: the solver's headers need only the name
}

namespace gw {

enum class RelaxationWeighting : int {
  exponential = 0,  // (3.102): 1 - (exp(x^beta) - 1) / (e - 1)
  spiky,            // (3.103): 1 - x^beta
  bell,             // 1 - W(1 - x) / W(0), W Wendland C2: zero slope at both faces (figure 3.16)
};

/// What the velocity is relaxed towards.
enum class RelaxationTarget : int {
  far_field = 0,  // the zone's wave field (null: still water, u = 0)
  outgoing,       // in front of an open boundary: u_target = n min(0, n . u), n the outer face's normal into the fluid
};

template <int Dim>
struct RelaxationZone {
  std::string name;
  Vec<Dim, double> lo, hi;  // the box (a band's clip box: the band outside it is not in the zone)
  int axis = 0;             // the zone's length runs along this axis ...
  int outer_side = 1;       // ... to its outer face at hi[axis] (+1) or lo[axis] (-1)
  // A band along a patch instead ("the volume that stretches from the boundary surface in the
  // normal direction", §3.9.2): patch >= 0 (an index into the solver's patches) makes the zone the
  // points within `width` of that patch, x_R = 1 - d / width with d the distance to it (x_R = 1 on
  // the patch); the outgoing target's normal n points from the closest point of the patch to the
  // point. axis and outer_side are then unused.
  Index patch = -1;
  double width = 0;
  RelaxationWeighting weighting = RelaxationWeighting::exponential;
  double beta = 3.5;
  // 0: (3.101) once per step with alpha_R(x_R). > 0 (1/s): a sponge, the blend per step
  // exp(-rate (1 - alpha_R) dt), its damping rate rising across the zone from 0 to `rate` with the
  // weighting's shape, independent of the step (docs/decisions/024-absorbing-zones.md).
  double rate = 0;
  RelaxationTarget target = RelaxationTarget::far_field;
  std::shared_ptr<const waves::WaveField> field;  // far_field target; null: still water
  Vec<Dim, double> field_origin = Vec<Dim, double>::Zero();  // the case point that is the field's origin (still-water level)
  bool velocity = true;     // relax the fluid velocity after the momentum step
  bool source = false;      // relax the pressure equation's interior source towards 0 (open boundaries)
  // Relax the free-surface elevation too, by mass (a Lagrangian cloud's surface moves only with
  // its points, and a column stretched in place is a density error the volume conservation
  // takes back): per column of width Delta, eta <- alpha eta + (1 - alpha) eta_target (3.101)
  // asks for a change D; a point is added on top of the column where D > Delta/2 and its top
  // point removed where D < -Delta/2 (relaxation.cpp). eta_target: the far field's elevation, or
  // 0 (still water) at field_origin's vertical coordinate.
  bool elevation = false;
  Index created = 0, removed = 0;  // the points the elevation relaxation made and removed so far
};

/// alpha_R at x_R in [0, 1].
inline double relaxation_weight(RelaxationWeighting w, double beta, double x) {
  x = std::min(1.0, std::max(0.0, x));
  switch (w) {
    case RelaxationWeighting::exponential:
      return 1.0 - (std::exp(std::pow(x, beta)) - 1.0) / (std::exp(1.0) - 1.0);
    case RelaxationWeighting::spiky:
      return 1.0 - std::pow(x, beta);
    case RelaxationWeighting::bell: {
      const double q = 1.0 - x;  // Wendland C2 (1 - q)^4 (1 + 4 q), W(0) = 1
      return 1.0 - std::pow(1.0 - q, 4) * (1.0 + 4.0 * q);
    }
  }
  return 1.0;
}

/// Whether x lies in the zone's box (closed).
template <int Dim, class V>
bool in_relaxation_box(const RelaxationZone<Dim>& z, const V& x) {
  for (int a = 0; a < Dim; ++a)
    if (double(x[a]) < z.lo[a] || double(x[a]) > z.hi[a]) return false;
  return true;
}

/// x_R of a point in a box zone, or a negative value outside the zone.
template <int Dim, class V>
double relaxation_coordinate(const RelaxationZone<Dim>& z, const V& x) {
  if (!in_relaxation_box(z, x)) return -1.0;
  const double len = z.hi[z.axis] - z.lo[z.axis];
  const double s = z.outer_side > 0 ? double(x[z.axis]) - z.lo[z.axis] : z.hi[z.axis] - double(x[z.axis]);
  return len > 0 ? s / len : 1.0;
}

}  // namespace gw
