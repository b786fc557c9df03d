// Inversion of the small symmetric tensors of the WLS operators (B_i (3.9), B~_i (3.43),
// B^_i (3.39)), with detection of ill-conditioned neighbourhoods.
//
// A neighbourhood with too few or nearly collinear (2D) / coplanar (3D) neighbours gives a
// (nearly) singular moment tensor M. We measure its isotropy kappa = det(M) / (tr(M)/d)^d,
// which is 1 for an isotropic neighbourhood and 0 for a degenerate one. Below
// kappa_min = sqrt(machine epsilon) the inverse would lose more than half of the digits, so
// the point is flagged and M + delta I (delta = kappa_min tr(M)/d, a ridge regularisation)
// is inverted instead: the operators stay finite and exact along the directions the
// neighbours resolve. A point without neighbours (tr M = 0) gets a zero inverse and is flagged.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Per-point stencil quality flags (bitwise).
enum StencilFlag : std::uint8_t {
  stencil_ok = 0,
  stencil_isolated = 1,         // no neighbour (or zero total weight): operators return 0
  stencil_ill_conditioned = 2,  // regularised inverse used
  stencil_degenerate = 4,       // an operator's normalising sum is not positive (e.g. (3.36) at a corner): value 0
};

template <class Real>
GW_HOST_DEVICE inline Real isotropy_threshold() {
  // sqrt(eps): 1.5e-8 in double, 3.5e-4 in float.
  return sizeof(Real) == sizeof(float) ? Real(3.4526698e-4) : Real(1.4901161193847656e-8);
}

template <class Real>
GW_HOST_DEVICE inline Real determinant(const Mat<2, Real>& m) {
  return m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
}
template <class Real>
GW_HOST_DEVICE inline Real determinant(const Mat<3, Real>& m) {
  return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
         m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

/// Inverse by the adjugate; the caller guarantees det != 0.
template <class Real>
GW_HOST_DEVICE inline Mat<2, Real> adjugate_inverse(const Mat<2, Real>& m, Real det) {
  Mat<2, Real> r;
  const Real s = Real(1) / det;
  r(0, 0) = m(1, 1) * s;
  r(0, 1) = -m(0, 1) * s;
  r(1, 0) = -m(1, 0) * s;
  r(1, 1) = m(0, 0) * s;
  return r;
}
template <class Real>
GW_HOST_DEVICE inline Mat<3, Real> adjugate_inverse(const Mat<3, Real>& m, Real det) {
  Mat<3, Real> r;
  const Real s = Real(1) / det;
  r(0, 0) = (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) * s;
  r(0, 1) = (m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2)) * s;
  r(0, 2) = (m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1)) * s;
  r(1, 0) = (m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2)) * s;
  r(1, 1) = (m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0)) * s;
  r(1, 2) = (m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2)) * s;
  r(2, 0) = (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0)) * s;
  r(2, 1) = (m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1)) * s;
  r(2, 2) = (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)) * s;
  return r;
}

/// inv = M^-1 (or the regularised / zero inverse); returns the StencilFlag that applies.
template <int Dim, class Real>
GW_HOST_DEVICE inline std::uint8_t guarded_inverse(const Mat<Dim, Real>& m, Mat<Dim, Real>& inv) {
  const Real tr = m.trace();
  if (!(tr > Real(0)) || !(tr < std::numeric_limits<Real>::max())) {  // also catches NaN and inf
    inv.setZero();
    return stencil_isolated;
  }
  const Real mean = tr / Real(Dim);
  Real scale = mean;
  for (int k = 1; k < Dim; ++k) scale *= mean;
  const Real det = determinant(m);
  const Real kappa_min = isotropy_threshold<Real>();
  if (det > kappa_min * scale) {
    inv = adjugate_inverse(m, det);
    return stencil_ok;
  }
  Mat<Dim, Real> r = m;
  for (int k = 0; k < Dim; ++k) r(k, k) += kappa_min * mean;
  inv = adjugate_inverse(r, determinant(r));
  return stencil_ill_conditioned;
}

}  // namespace gw
