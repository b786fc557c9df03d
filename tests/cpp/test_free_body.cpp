// The free rigid body of greenwater/solver/free_body.hpp: Newton and Euler (2.52, 2.53) integrated
// by symplectic Euler, the added mass that stabilises the staggered coupling, constraints and
// contact.
#include <gtest/gtest.h>

#include <cmath>

#include "greenwater/solver/free_body.hpp"

namespace gw {
namespace {

using V2 = Vec<2, double>;
using V3 = Vec<3, double>;

FreeBodyProperties<2> plate(double mass) {
  FreeBodyProperties<2> p;
  p.mass = mass;
  p.inertia = mass * 0.1;
  p.centre0 = V2(1.0, 2.0);
  p.translation_free = {true, true};
  p.rotation_free = {true};
  return p;
}

TEST(FreeBody, FallsUnderGravityAsSymplecticEulerDoes) {
  const FreeBodyProperties<2> p = plate(3.0);
  BodyMotion<2, double> m;
  m.centre = p.centre0;
  const V2 g(0.0, -9.81);
  const double dt = 1e-3;
  for (int n = 1; n <= 100; ++n) {
    m = advance_free_body<2>(p, m, V2::Zero(), 0.0, g, 0.0, dt);
    EXPECT_NEAR(m.velocity.y(), -9.81 * n * dt, 1e-12);
  }
  // x_n = x_0 + dt^2 g n (n + 1) / 2, and the pose carries the t = 0 centre to the new one
  EXPECT_NEAR(m.centre.y(), 2.0 - 9.81 * dt * dt * 100 * 101 / 2, 1e-12);
  EXPECT_NEAR((m.pose.to_world(p.centre0) - m.centre).norm(), 0.0, 1e-12);
}

/// A model of the staggered coupling: the fluid's load answers the wall acceleration of the
/// step before with -m_a a (an added mass m_a), plus the buoyancy that balances the weight.
double settle(double mass, double added_fluid, double added_star, int steps) {
  FreeBodyProperties<2> p = plate(mass);
  BodyMotion<2, double> m;
  m.centre = p.centre0;
  const V2 g(0.0, -9.81);
  const V2 buoyancy(0.0, 0.5 * mass * 9.81);  // half the weight: the body accelerates downwards
  for (int n = 0; n < steps; ++n) {
    const V2 load = buoyancy - added_fluid * m.acceleration;
    m = advance_free_body<2>(p, m, load, 0.0, g, added_star, 1e-3);
  }
  return m.acceleration.y();
}

TEST(FreeBody, TheAddedMassStabilisesTheStaggeredCoupling) {
  const double m = 1.0, ma = 3.0;  // a light body: the fluid's added mass is three times its own
  const double exact = -0.5 * m * 9.81 / (m + ma);
  // explicit staggering: a_{n+1} = (F_ext - m_a a_n) / m grows by -m_a / m = -3 per step
  EXPECT_GT(std::abs(settle(m, ma, 0.0, 30)), 1e6);
  // with m* = m_a the answer is exact after one step; with a crude m* it still converges
  EXPECT_NEAR(settle(m, ma, ma, 30), exact, 1e-12);
  EXPECT_NEAR(settle(m, ma, 2.0 * ma, 200), exact, 1e-9);
  EXPECT_NEAR(settle(m, ma, 0.5 * ma, 200), exact, 1e-9);
  // an added mass never changes the state at rest: no load, no acceleration
  EXPECT_NEAR(settle(m, 0.0, 10.0, 2000), -0.5 * 9.81, 1e-9);
}

TEST(FreeBody, ConstrainedDegreesOfFreedomKeepTheirVelocity) {
  FreeBodyProperties<2> p = plate(2.0);
  p.translation_free = {false, true};  // heave only
  p.rotation_free = {false};
  BodyMotion<2, double> m;
  m.centre = p.centre0;
  m.velocity = V2(0.5, 0.0);  // a constrained component moves at its initial speed
  for (int n = 0; n < 10; ++n) m = advance_free_body<2>(p, m, V2(4.0, 2.0), 3.0, V2(0.0, -9.81), 0.0, 0.1);
  EXPECT_DOUBLE_EQ(m.velocity.x(), 0.5);
  EXPECT_NEAR(m.centre.x(), 1.0 + 0.5 * 1.0, 1e-12);
  EXPECT_NEAR(m.velocity.y(), 10 * 0.1 * (2.0 / 2.0 - 9.81), 1e-12);
  EXPECT_EQ(m.angular_velocity, 0.0);
}

TEST(FreeBody, AMomentSpinsTheBodyAboutItsCentre) {
  FreeBodyProperties<2> p = plate(2.0);  // I = 0.2
  BodyMotion<2, double> m;
  m.centre = p.centre0;
  for (int n = 0; n < 100; ++n) m = advance_free_body<2>(p, m, V2::Zero(), 0.4, V2::Zero(), 0.0, 0.01);
  EXPECT_NEAR(m.angular_velocity, 0.4 / 0.2 * 1.0, 1e-12);
  EXPECT_NEAR(std::atan2(m.pose.rotation(1, 0), m.pose.rotation(0, 0)), 2.0 * 0.01 * 0.01 * 100 * 101 / 2, 1e-12);
  EXPECT_NEAR((m.pose.to_world(p.centre0) - m.centre).norm(), 0.0, 1e-12);
}

TEST(FreeBody, ATorqueFreeSpinAboutAPrincipalAxisStaysThere) {
  FreeBodyProperties<3> p;
  p.mass = 1.0;
  p.inertia = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  p.translation_free = {true, true, true};
  p.rotation_free = {true, true, true};
  BodyMotion<3, double> m;
  m.angular_velocity = V3(0.0, 0.0, 2.0);
  for (int n = 0; n < 1000; ++n) m = advance_free_body<3>(p, m, V3::Zero(), V3::Zero(), V3::Zero(), 0.0, 1e-3);
  EXPECT_NEAR((m.angular_velocity - V3(0.0, 0.0, 2.0)).norm(), 0.0, 1e-12);
  // turned by 2 rad about z; the rotation stays orthonormal
  EXPECT_NEAR(std::atan2(m.pose.rotation(1, 0), m.pose.rotation(0, 0)), 2.0, 1e-9);
  EXPECT_NEAR((m.pose.rotation.transpose() * m.pose.rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  // (2.53) with a moment about an axis that is not principal in the world: dL/dt = Q exactly for
  // L = R I R^T omega (the stepped quantity), and I alpha = Q up to the step's turn, O(dt)
  BodyMotion<3, double> r;
  const V3 q(0.3, -0.2, 0.1);
  r = advance_free_body<3>(p, r, V3::Zero(), q, V3::Zero(), 0.0, 1e-3);
  const Eigen::Matrix3d& R1 = r.pose.rotation;
  EXPECT_NEAR((R1 * p.inertia * R1.transpose() * r.angular_velocity - 1e-3 * q).norm(), 0.0, 1e-15);
  EXPECT_NEAR((p.inertia * r.angular_acceleration - q).norm(), 0.0, 1e-6 * q.norm());
  // a spin about no principal axis, without a moment, keeps L exactly over many steps
  BodyMotion<3, double> s;
  s.angular_velocity = V3(2.0, 0.3, 1.0);
  const V3 l0 = p.inertia * s.angular_velocity;
  for (int n = 0; n < 2000; ++n) s = advance_free_body<3>(p, s, V3::Zero(), V3::Zero(), V3::Zero(), 0.0, 1e-3);
  EXPECT_NEAR((s.pose.rotation * p.inertia * s.pose.rotation.transpose() * s.angular_velocity - l0).norm(), 0.0, 1e-12);
}

TEST(FreeBody, ContactStopsThePointThatHitsTheWall) {
  FreeBodyProperties<2> p = plate(2.0);
  BodyMotion<2, double> m;
  m.centre = p.centre0;
  m.velocity = V2(0.0, -1.0);
  m.angular_velocity = 0.0;
  const V2 corner = m.centre + V2(0.5, -0.5);  // touching a floor whose normal (into the wall) is -y
  resolve_contact<2>(p, m, corner, V2(0.0, -1.0), 0.01);
  EXPECT_NEAR(m.point_velocity(corner).y(), 0.0, 1e-12);  // no velocity into the floor is left
  EXPECT_NEAR(m.centre.y(), 2.0 + 0.01, 1e-12);           // pushed out by the depth
  EXPECT_GT(m.angular_velocity, 0.0);  // the floor pushes the right-hand corner up: counter-clockwise
  // a point moving away from the wall is left alone
  BodyMotion<2, double> up;
  up.centre = p.centre0;
  up.velocity = V2(0.0, 1.0);
  resolve_contact<2>(p, up, corner, V2(0.0, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(up.velocity.y(), 1.0);
}

TEST(FreeBody, AutomaticAddedMassIsTheFlatPlatesOne) {
  // 2D: a plate of width L on the surface, rho pi L^2 / 8; 3D: a disc, (4/3) rho a^3
  EXPECT_NEAR(automatic_added_mass<2>(1000.0, 0.4), 1000.0 * M_PI * 0.16 / 8, 1e-9);
  const double a = 0.2;
  EXPECT_NEAR(automatic_added_mass<3>(1000.0, M_PI * a * a) / (4.0 / 3 * 1000 * a * a * a), 1.0, 0.01);
}

}  // namespace
}  // namespace gw
