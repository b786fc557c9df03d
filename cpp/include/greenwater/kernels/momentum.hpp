// The momentum equation's per-point kernels (thesis §3.7): the pressure force kept only along
// the directions the gradient stencil resolves. Launched by cpp/src/solver/momentum.cpp, which
// explains the choice (docs/decisions/009-gradient-resolution.md).
#pragma once

#include <cstdint>

#include <Eigen/Eigenvalues>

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

}  // namespace gw
