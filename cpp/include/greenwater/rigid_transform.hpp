// The rigid placement of a body (a boundary patch) in the world: x_world = R x_body + t.
//
// Geometry and its BVH stay in body coordinates; a moving body only updates R and t, and a
// query location is taken to body coordinates first (thesis §4.2.3: "the test being performed
// for such structure firstly transforms global coordinates of a location vector into local
// coordinates of the partitioning structure").
#pragma once

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

template <int Dim, class Real>
struct RigidTransform {
  Mat<Dim, Real> rotation = Mat<Dim, Real>::Identity();  // R, orthonormal with det R = +1
  Vec<Dim, Real> translation = Vec<Dim, Real>::Zero();   // t

  GW_HOST_DEVICE Vec<Dim, Real> to_world(const Vec<Dim, Real>& x_body) const { return rotation * x_body + translation; }
  GW_HOST_DEVICE Vec<Dim, Real> to_body(const Vec<Dim, Real>& x_world) const {
    return rotation.transpose() * (x_world - translation);
  }
  /// Directions (normals, velocities) rotate without the translation.
  GW_HOST_DEVICE Vec<Dim, Real> direction_to_world(const Vec<Dim, Real>& d_body) const { return rotation * d_body; }
};

}  // namespace gw
