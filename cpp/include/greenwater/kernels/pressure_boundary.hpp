// The boundary rows of the pressure equation (thesis §3.6): the free-surface Dirichlet value
// (3.53) and the wall Neumann value (3.75). Launched by cpp/src/solver/pressure_boundary.cpp,
// which explains lambda_B (docs/decisions/004-wall-feedback-lambda-b.md).
#pragma once

#include "greenwater/poisson.hpp"

namespace gw {

/// (3.53): a free-surface point is a Dirichlet row, p = rho s Delta max(0, -n . g) (p_air = 0 at
/// the surface, `offset` = s Delta beyond the point along its normal).
template <int Dim, class Real>
struct FreeSurfaceDirichletKernel {
  const std::uint8_t* surface;
  const Vec<Dim, Real>* normal;  // free-surface normals
  Vec<Dim, Real> gravity;
  Real density, offset;
  BoundaryCondition* kind;
  Real* value;

  GW_HOST_DEVICE void operator()(Index i) const {
    if (!surface[i]) return;
    const Real load = -normal[i].dot(gravity);
    kind[i] = BoundaryCondition::dirichlet;
    value[i] = density * offset * (load > Real(0) ? load : Real(0));
  }
};

/// Boundary point b = fluid_count + k: under a Dirichlet parent, a Dirichlet row at the parent's
/// value; else the Neumann row (3.75) through the parent p,
/// n . grad p = rho n . [g - nu curl curl u_p - (1 + lambda_B) dg/dt + lambda_B a_p],
/// curl curl u = grad(div u) - lap u (2.23).
template <int Dim, class Real>
struct WallNeumannKernel {
  using VecT = Vec<Dim, Real>;
  Index fluid_count;
  const Index* parent;
  const VecT* wall_normal;
  const VecT* acceleration;         // the boundary point's dg/dt, the parent's last acceleration
  const VecT* divergence_gradient;  // grad div u
  const VecT* viscous;              // lap u
  VecT gravity;
  Real density, viscosity, lambda_b;
  BoundaryCondition* kind;
  VecT* normal;
  Index* row_parent;
  Real* value;

  GW_HOST_DEVICE void operator()(Index k) const {
    const Index b = fluid_count + k;
    const Index p = parent[b];
    const VecT nrm = wall_normal[b];
    if (kind[p] == BoundaryCondition::dirichlet) {
      kind[b] = BoundaryCondition::dirichlet;
      value[b] = value[p];
      return;
    }
    kind[b] = BoundaryCondition::neumann;
    normal[b] = nrm;
    row_parent[b] = p;
    const VecT ccu = divergence_gradient[p] - viscous[p];
    const VecT dgdt = acceleration[b];
    value[b] = density * nrm.dot(gravity - viscosity * ccu - (Real(1) + lambda_b) * dgdt + lambda_b * acceleration[p]);
  }
};

}  // namespace gw
