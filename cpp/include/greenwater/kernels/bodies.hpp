// Per-boundary-point work of the bodies phase (cpp/src/solver/bodies.cpp, thesis §2.8): the wall
// velocity (2.54) and acceleration (2.55) of a moving body's wall points, and carrying the points
// with their body to the step's end. Indexed by boundary point k (cloud index fluid_count + k);
// arrays named per patch are indexed by the point's patch.
#pragma once

#include "greenwater/point_cloud.hpp"
#include "greenwater/rigid_transform.hpp"
#include "greenwater/solver/body_motion.hpp"

namespace gw {

/// g and dg/dt of the body at t + dt, taken at the body point the wall point becomes:
/// next(previous^-1(x_b)). No-slip: u_b = g; free-slip: the parent's tangential velocity and the
/// wall's normal one (table 2.1). Points of fixed patches are left alone.
template <int Dim, class Real>
struct WallMotionKernel {
  using VecT = Vec<Dim, Real>;
  Index fluid_count;
  const Index* patch;
  const Index* parent;
  const PointKind* kind;
  const VecT* position;
  const VecT* normal;
  const Index* body_of_patch;                  // per patch, -1: fixed
  const BodyMotion<Dim, Real>* motion;         // per patch: its body at t + dt
  const RigidTransform<Dim, Real>* next;       // per patch: its transform at t + dt
  const RigidTransform<Dim, Real>* previous;   // per patch: its transform at t
  const VecT* surface_velocity;                // per patch: a lid's tangential velocity
  VecT* velocity;
  VecT* acceleration;

  GW_HOST_DEVICE void operator()(Index k) const {
    const Index b = fluid_count + k;
    const Index p = patch[b];
    if (body_of_patch[p] < 0) return;
    const BodyMotion<Dim, Real>& m = motion[p];
    const VecT x = next[p].to_world(previous[p].to_body(position[b]));
    const VecT n = normal[b];
    const VecT g = surface_velocity[p] - surface_velocity[p].dot(n) * n + m.point_velocity(x);
    if (kind[b] == PointKind::free_slip_wall) {
      const VecT up = velocity[parent[b]];
      velocity[b] = up - (up - g).dot(n) * n;
    } else {
      velocity[b] = g;
    }
    acceleration[b] = m.point_acceleration(x);
  }
};

/// A moving body's wall points carried to its placement at t + dt: position and normal.
template <int Dim, class Real>
struct CarryWithBodyKernel {
  using VecT = Vec<Dim, Real>;
  Index fluid_count;
  const Index* patch;
  const Index* body_of_patch;
  const RigidTransform<Dim, Real>* now;        // per patch: its transform at t + dt
  const RigidTransform<Dim, Real>* previous;   // per patch: its transform at t
  VecT* position;
  VecT* normal;

  GW_HOST_DEVICE void operator()(Index k) const {
    const Index b = fluid_count + k;
    const Index p = patch[b];
    if (body_of_patch[p] < 0) return;
    position[b] = now[p].to_world(previous[p].to_body(position[b]));
    normal[b] = now[p].rotation * VecT(previous[p].rotation.transpose() * normal[b]);
  }
};

}  // namespace gw
