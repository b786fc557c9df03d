// The wall constraint on advected points (cpp/src/solver/boundary_points.cpp,
// docs/decisions/003-wall-clearance-and-wall-constraint.md), per point and patch.
#pragma once

#include "greenwater/kernels/patch_queries.hpp"
#include "greenwater/solver/body_motion.hpp"

namespace gw {

/// A point whose path this step crossed the patch and ended behind it is put back `clearance`
/// in front of the nearest wall point (or back where it came from); a point closer than the
/// clearance to the inside of a face is moved out to it. Its velocity relative to the wall
/// (the surface velocity plus, on a moving body, the rigid velocity (2.54) at the wall point)
/// loses the component into the wall. Up to d passes (corners). On a moving body the start of
/// the path is carried with the body (`previous` placement to the patch's current one), so a
/// crossing is one relative to the wall.
template <int Dim, class Real>
struct WallConstraintKernel {
  using VecT = Vec<Dim, Real>;
  PatchView<Dim, Real> patch;
  VecT surface_velocity;
  Real clearance, reach;
  const VecT* start;  // positions at the start of the step
  VecT* x;
  VecT* u;
  bool moving = false;
  BodyMotion<Dim, Real> motion;          // of the patch's body at the step's end
  RigidTransform<Dim, Real> previous;    // the patch's placement at the step's start

  GW_HOST_DEVICE void operator()(Index i) const {
    const VecT from = moving ? patch.transform.to_world(previous.to_body(start[i])) : start[i];
    for (int pass = 0; pass < Dim; ++pass) {
      const ClosestPoint<Dim, Real> c = closest_point(patch, x[i], reach);
      if (!c.found()) return;
      bool touching = false;
      if (pass == 0 && segment_crosses(patch, from, x[i])) {
        x[i] = c.signed_distance > Real(0) ? VecT(c.point - clearance * c.normal) : from;
        touching = true;
      } else if (c.feature == Feature::interior && c.signed_distance > -clearance * Real(1.01)) {
        if (c.signed_distance > -clearance) x[i] = c.point - clearance * c.normal;
        touching = true;  // a point resting at the clearance also loses its velocity into the wall
      }
      if (!touching) return;
      const VecT g = moving ? VecT(surface_velocity + motion.point_velocity(c.point)) : surface_velocity;
      const Real un = (u[i] - g).dot(c.normal);
      if (un > Real(0)) u[i] -= un * c.normal;
    }
  }
};

}  // namespace gw
