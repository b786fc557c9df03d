// A free rigid body moved by the fluid's load, its weight and contact with fixed walls (thesis
// §2.8.1: Newton's law (2.52) and Euler's law (2.53)), weakly coupled to the fluid step.
//
// Staggering (bodies.cpp): the step from t_n to t_n+1 moves the body with
//   (m + m*) a_{n+1} = F_n + m g + m* a_n                          (2.52 with an added mass m*)
//   v_{n+1} = v_n + dt a_{n+1},   x_{n+1} = x_n + dt v_{n+1}        (symplectic Euler)
// where F_n is the fluid's load of the step before (its pressure solve saw the wall acceleration
// a_n). Without m* this explicit coupling is unstable once the fluid's added mass m_a exceeds the
// body's m: F_n ~ -m_a a_n, so a_{n+1} ~ -(m_a / m) a_n. With m* the error is multiplied by
// (m* - m_a) / (m + m*) per step, below 1 in magnitude for any m* > (m_a - m) / 2, and the state
// at rest (a = 0) is unchanged: m* stabilises the coupling without changing its equilibria.
// The automatic m* is the added mass of a flat plate as wide as the wetted surface (an upper
// bound for bodies that are not flat): rho pi L^2 / 8 in 2D (L the wetted length), and
// 0.24 rho A^(3/2) in 3D (a disc of area A on one side, (4/3) rho (A/pi)^(3/2)); the rotation
// gets the added inertia (m* / m) I. docs/decisions/019-free-body-coupling.md measures it.
// Rotation in 3D with every axis free: the angular momentum L = R I R^T omega is stepped
// (L_{n+1} = L_n + dt Q), so that a body spinning in air keeps L exactly; R_{n+1} turns by the
// omega of L_{n+1} at R_n, as x_{n+1} moves by v_{n+1}.
//
// Constraints: a degree of freedom that is not free keeps its initial velocity (zero unless
// given) and gets no acceleration; rotations are about the world's axes (2D: one, about z).
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "greenwater/solver/body_motion.hpp"

namespace gw {

template <int Dim>
using InertiaTensor = std::conditional_t<Dim == 2, double, Eigen::Matrix3d>;

template <int Dim>
struct FreeBodyProperties {
  static constexpr int rotations = Dim == 2 ? 1 : 3;
  double mass = 0;  // kg (kg per metre of span in 2D)
  /// about the centre of gravity, in the body's t = 0 orientation (2D: I_zz)
  InertiaTensor<Dim> inertia{};
  Vec<Dim, double> centre0 = Vec<Dim, double>::Zero();  // the centre of gravity at t = 0
  std::array<bool, Dim> translation_free{};
  std::array<bool, rotations> rotation_free{};
  /// m* of the staggered coupling (kg): < 0 takes the automatic one from the wetted surface
  double added_mass = -1;
  /// which load moves it: the sum over its boundary points (false) or the integral over its
  /// real geometry (true; BodyLoads::surface_force)
  bool surface_loads = true;
};

namespace detail {
inline Eigen::Matrix3d rotation_of(const Vec<3, double>& w, double dt) {
  const double a = w.norm() * dt;
  if (a == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w.normalized()).toRotationMatrix();
}
}  // namespace detail

/// The automatic added mass m* for a body whose wetted surface is `wetted` (m in 2D, m^2 in 3D).
template <int Dim>
double automatic_added_mass(double density, double wetted) {
  if constexpr (Dim == 2) {
    return density * 3.14159265358979323846 * wetted * wetted / 8;
  } else {
    return 0.24 * density * std::pow(wetted, 1.5);
  }
}

/// The body's motion at t + dt from its motion now, the fluid's force and moment (about the
/// centre of gravity) of the last step, the gravity g and the added mass m* (header comment).
template <int Dim>
BodyMotion<Dim, double> advance_free_body(const FreeBodyProperties<Dim>& p, const BodyMotion<Dim, double>& now,
                                          const Vec<Dim, double>& force, const Curl<Dim, double>& moment,
                                          const Vec<Dim, double>& gravity, double added_mass, double dt) {
  BodyMotion<Dim, double> next = now;
  const double m = p.mass, ms = added_mass;
  // (2.52) with the added mass
  Vec<Dim, double> a = (force + m * gravity + ms * now.acceleration) / (m + ms);
  for (int k = 0; k < Dim; ++k)
    if (!p.translation_free[static_cast<std::size_t>(k)]) a[k] = 0;
  next.acceleration = a;
  next.velocity = now.velocity + dt * a;
  next.centre = now.centre + dt * next.velocity;
  const double k_added = m > 0 ? ms / m : 0;  // the added inertia (m*/m) I
  if constexpr (Dim == 2) {
    double alpha = p.rotation_free[0] ? (moment + k_added * p.inertia * now.angular_acceleration) /
                                            ((1 + k_added) * p.inertia)
                                      : 0.0;
    next.angular_acceleration = alpha;
    next.angular_velocity = now.angular_velocity + dt * alpha;
    const double th = std::atan2(now.pose.rotation(1, 0), now.pose.rotation(0, 0)) + dt * next.angular_velocity;
    next.pose.rotation << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  } else {
    // (2.53) in the world frame: I_w = R I R^T, I_w alpha = Q - omega x I_w omega, i.e.
    // dL/dt = Q for the angular momentum L = I_w omega
    const Eigen::Matrix3d R = now.pose.rotation;
    const Eigen::Matrix3d Iw = R * p.inertia * R.transpose();
    const Vec<3, double> w = now.angular_velocity;
    const bool all_free = p.rotation_free[0] && p.rotation_free[1] && p.rotation_free[2];
    if (all_free) {
      // Every rotation free: step L itself, L_{n+1} = L_n + dt T, which keeps L exactly where
      // there is no moment (explicit Euler on omega let |L| and the energy grow by ~1 % in a
      // dozen steps of a spinning box in air). T = (Q + k (I_w alpha_n + omega x I_w omega)) / (1 + k)
      // is the alpha form's dL/dt with the added inertia k I (k = m*/m), = Q once alpha settles.
      const Vec<3, double> torque =
          (moment + k_added * (Iw * now.angular_acceleration + w.cross(Iw * w))) / (1 + k_added);
      const Vec<3, double> L = Iw * w + dt * torque;
      // symplectic in the rotation as in the translation: R_{n+1} from the new L at R_n
      const Vec<3, double> w_turn = Iw.ldlt().solve(L);
      next.pose.rotation = detail::rotation_of(w_turn, dt) * R;
      const Eigen::Matrix3d R1 = next.pose.rotation;
      next.angular_velocity = (R1 * p.inertia * R1.transpose()).ldlt().solve(L);
      next.angular_acceleration = (next.angular_velocity - w) / dt;
    } else {
      // constrained axes: alpha with the fixed components zeroed
      Vec<3, double> alpha = ((1 + k_added) * Iw).ldlt().solve(Vec<3, double>(moment - w.cross(Iw * w) +
                                                                            k_added * Iw * now.angular_acceleration));
      for (int k = 0; k < 3; ++k)
        if (!p.rotation_free[static_cast<std::size_t>(k)]) alpha[k] = 0;
      next.angular_acceleration = alpha;
      next.angular_velocity = w + dt * alpha;
      next.pose.rotation = detail::rotation_of(next.angular_velocity, dt) * R;
    }
  }
  next.pose.translation = next.centre - next.pose.rotation * p.centre0;
  return next;
}

/// One contact of a body point with a fixed wall: the point x (world) is `depth` inside the
/// wall's clearance along n (the wall's normal, out of the fluid, i.e. into the wall). Removes
/// the point's velocity into the wall by an impulse (no rebound, no friction) and moves the body
/// out by `depth` along -n (in its free directions).
template <int Dim>
void resolve_contact(const FreeBodyProperties<Dim>& p, BodyMotion<Dim, double>& b, const Vec<Dim, double>& x,
                     const Vec<Dim, double>& n, double depth) {
  Vec<Dim, double> inv_mass_dir = n / p.mass;
  for (int k = 0; k < Dim; ++k)
    if (!p.translation_free[static_cast<std::size_t>(k)]) inv_mass_dir[k] = 0;
  const Vec<Dim, double> r = x - b.centre;
  const double vn = b.point_velocity(x).dot(n);
  if constexpr (Dim == 2) {
    const double rn = r[0] * n[1] - r[1] * n[0];
    const double inv_i = p.rotation_free[0] ? rn / p.inertia : 0.0;
    const double k = inv_mass_dir.dot(n) + inv_i * rn;
    if (vn > 0 && k > 0) {
      const double j = vn / k;
      b.velocity -= j * inv_mass_dir;
      b.angular_velocity -= j * inv_i;
    }
  } else {
    const Eigen::Matrix3d Iw = b.pose.rotation * p.inertia * b.pose.rotation.transpose();
    Vec<3, double> ang = Iw.ldlt().solve(Vec<3, double>(r.cross(n)));
    for (int k = 0; k < 3; ++k)
      if (!p.rotation_free[static_cast<std::size_t>(k)]) ang[k] = 0;
    const double k = inv_mass_dir.dot(n) + ang.cross(r).dot(n);
    if (vn > 0 && k > 0) {
      const double j = vn / k;
      b.velocity -= j * inv_mass_dir;
      b.angular_velocity -= j * ang;
    }
  }
  // out of the wall along -n, by translation (what the free directions allow)
  Vec<Dim, double> out = -depth * n;
  for (int k = 0; k < Dim; ++k)
    if (!p.translation_free[static_cast<std::size_t>(k)]) out[k] = 0;
  b.centre += out;
  b.pose.translation += out;
  if (b.acceleration.dot(n) > 0) b.acceleration -= b.acceleration.dot(n) * n;
}

}  // namespace gw
