// The momentum equation's per-point kernels (thesis §3.7): the pressure force kept only along
// the directions the gradient stencil resolves, and the velocity update of table 3.1. Launched by
// cpp/src/solver/momentum.cpp, which explains the choices (docs/decisions/009-gradient-resolution.md).
#pragma once

#include <cstdint>

#include <Eigen/Eigenvalues>

#include "greenwater/solver/solver_settings.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Removes from grad p_i (3.10) its components along the eigenvectors of the moment whose
/// eigenvalue is below `resolution` times the largest; B_i is the inverse moment, so its
/// eigenvalues are 1 / lambda_k (closed form for 2x2 and 3x3).
template <int Dim, class Real>
struct GradientResolutionKernel {
  const Mat<Dim, Real>* renormalisation;  // B_i (3.9)
  const std::uint8_t* no_force;           // points with no pressure force at all
  Real resolution;
  Vec<Dim, Real>* gradient;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (no_force[i]) return;
    using Plain = Eigen::Matrix<Real, Dim, Dim>;
    Eigen::SelfAdjointEigenSolver<Plain> es;
    es.computeDirect(Plain(renormalisation[i]));
    const auto& mu = es.eigenvalues();  // ascending: mu(0) = 1 / lambda_max
    if (!(mu(Dim - 1) * resolution > mu(0))) return;
    Vec<Dim, Real> g = gradient[i];
    for (int k = 0; k < Dim; ++k)
      if (mu(k) * resolution > mu(0)) g -= es.eigenvectors().col(k).dot(g) * es.eigenvectors().col(k);
    gradient[i] = g;
  }
};

/// a = -grad p / rho + nu lap u + g (3.77), integrated over the step (table 3.1): BDF1
/// u = u_n + dt a; BDF2 with a variable step u = c0 (dt a + c1 u_n - c2 u_{n-1}); BDFA
/// u = u_n + dt (3/2 a - 1/2 a_n). Stores a, and a_n as the previous acceleration.
template <int Dim, class Real>
struct VelocityUpdateKernel {
  using VecT = Vec<Dim, Real>;
  VelocityScheme scheme;  // bdf1 on the first step (no history)
  Real dt, density, viscosity;
  Real c0, c1, c2;        // BDF2: (1 + r) / (1 + 2 r), 1 + r, r^2 / (1 + r), r = dt / dt_{n-1}
  VecT gravity;
  const VecT* pressure_gradient;
  const VecT* viscous;    // lap u
  const VecT* velocity_start;
  const VecT* velocity_previous;
  const VecT* acceleration_start;
  VecT* acceleration_previous;
  VecT* acceleration;
  VecT* velocity;

  GW_HOST_DEVICE void operator()(Index i) const {
    const VecT a = -pressure_gradient[i] / density + viscosity * viscous[i] + gravity;  // (3.77)
    VecT un;
    if (scheme == VelocityScheme::bdf1) {
      un = velocity_start[i] + dt * a;
    } else if (scheme == VelocityScheme::bdf2) {
      un = c0 * (dt * a + c1 * velocity_start[i] - c2 * velocity_previous[i]);
    } else {
      un = velocity_start[i] + dt * (Real(1.5) * a - Real(0.5) * acceleration_start[i]);
    }
    acceleration_previous[i] = acceleration_start[i];
    acceleration[i] = a;
    velocity[i] = un;
  }
};

/// Lagrangian advection: order 1 x += u_{n+1} dt (3.87); order 2 (3.88) as the Taylor series about
/// the step start, x += [u_n + 1/2 (u_{n+1} - u_n)] dt; order 3 plus 1/6 (a_{n+1} - a_n) dt^2 (3.89).
template <int Dim, class Real>
struct AdvectionKernel {
  using VecT = Vec<Dim, Real>;
  int order;   // 1 or 2 (3 is 2 with the jerk term)
  bool jerk;   // order 3 with a last acceleration
  Real dt;
  const VecT* velocity;
  const VecT* velocity_start;
  const VecT* acceleration;
  const VecT* acceleration_start;
  VecT* position;

  GW_HOST_DEVICE void operator()(Index i) const {
    const VecT& un = velocity[i];
    VecT dx;
    if (order == 1) dx = un * dt;
    else dx = (velocity_start[i] + Real(0.5) * (un - velocity_start[i])) * dt;
    if (jerk) dx += (acceleration[i] - acceleration_start[i]) * (dt * dt / Real(6));
    position[i] += dx;
  }
};

}  // namespace gw
