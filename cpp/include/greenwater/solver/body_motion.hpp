// A rigid body's placement and motion at one instant, and the velocity and acceleration of any
// point that moves with it (thesis §2.8.2, eqs. 2.54 and 2.55).
//
// The body's patches keep the coordinates they were given at t = 0; `pose` maps those to the
// world now. The velocities refer to the body's reference point (its centre of gravity), whose
// world position is `centre`. Angular quantities are the out-of-plane component in 2D and a
// vector in 3D (Curl<Dim, Real>).
#pragma once

#include <functional>

#include "greenwater/rigid_transform.hpp"
#include "greenwater/types.hpp"

namespace gw {

namespace detail {
template <class Real>
GW_HOST_DEVICE inline Vec<2, Real> angular_cross(Real w, const Vec<2, Real>& r) {
  return Vec<2, Real>(-w * r[1], w * r[0]);
}
template <class Real>
GW_HOST_DEVICE inline Vec<3, Real> angular_cross(const Vec<3, Real>& w, const Vec<3, Real>& r) {
  // written out: the kernels that call it also compile for the device
  return Vec<3, Real>(w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]);
}
template <class Real>
GW_HOST_DEVICE inline Real zero_curl(Real*) { return Real(0); }
template <class Real>
GW_HOST_DEVICE inline Vec<3, Real> zero_curl(Vec<3, Real>*) { return Vec<3, Real>::Zero(); }
}  // namespace detail

template <int Dim, class Real>
struct BodyMotion {
  using VecT = Vec<Dim, Real>;
  using AngularT = Curl<Dim, Real>;
  RigidTransform<Dim, Real> pose;                  // t = 0 coordinates -> world
  VecT centre = VecT::Zero();                      // x_COG in the world
  VecT velocity = VecT::Zero();                    // g_COG
  VecT acceleration = VecT::Zero();                // dg_COG/dt
  AngularT angular_velocity = detail::zero_curl(static_cast<AngularT*>(nullptr));      // omega
  AngularT angular_acceleration = detail::zero_curl(static_cast<AngularT*>(nullptr));  // alpha

  /// (2.54): g(x) = g_COG + omega x (x - x_COG)
  GW_HOST_DEVICE VecT point_velocity(const VecT& x) const { return velocity + detail::angular_cross(angular_velocity, VecT(x - centre)); }
  /// (2.55): dg/dt = dg_COG/dt + alpha x r + omega x (omega x r), r = x - x_COG
  GW_HOST_DEVICE VecT point_acceleration(const VecT& x) const {
    const VecT r = x - centre;
    return acceleration + detail::angular_cross(angular_acceleration, r) +
           detail::angular_cross(angular_velocity, VecT(detail::angular_cross(angular_velocity, r)));
  }

  /// The same motion in another precision (laws are evaluated in double, the step runs in Real).
  template <class R2>
  BodyMotion<Dim, R2> cast() const {
    BodyMotion<Dim, R2> m;
    m.pose.rotation = pose.rotation.template cast<R2>();
    m.pose.translation = pose.translation.template cast<R2>();
    m.centre = centre.template cast<R2>();
    m.velocity = velocity.template cast<R2>();
    m.acceleration = acceleration.template cast<R2>();
    if constexpr (Dim == 2) {
      m.angular_velocity = R2(angular_velocity);
      m.angular_acceleration = R2(angular_acceleration);
    } else {
      m.angular_velocity = angular_velocity.template cast<R2>();
      m.angular_acceleration = angular_acceleration.template cast<R2>();
    }
    return m;
  }
};

/// A prescribed motion: the body's motion at simulated time t (seconds). Laws are evaluated in
/// double precision, once per step and body (bodies.cpp).
template <int Dim>
using MotionLaw = std::function<BodyMotion<Dim, double>(double t)>;

/// The fluid's load on a body (bodies.cpp): force and moment about the centre of gravity, from
/// the wall pressure and the viscous stress on the body's boundary points.
template <int Dim>
struct BodyLoads {
  Vec<Dim, double> force = Vec<Dim, double>::Zero();
  Curl<Dim, double> moment = detail::zero_curl(static_cast<Curl<Dim, double>*>(nullptr));
  Vec<Dim, double> pressure_force = Vec<Dim, double>::Zero();  // the pressure part of `force`
  double wetted_area = 0;  // of the boundary points that carried the load (m^2; m in 2D)
  /// The same load integrated over the body's real geometry (its segments or triangles, exact
  /// normals and areas), the traction interpolated from the boundary points near each
  /// quadrature point; `surface_wetted_area` is the part of the geometry they wet.
  Vec<Dim, double> surface_force = Vec<Dim, double>::Zero();
  Curl<Dim, double> surface_moment = detail::zero_curl(static_cast<Curl<Dim, double>*>(nullptr));
  double surface_wetted_area = 0;
};

}  // namespace gw
