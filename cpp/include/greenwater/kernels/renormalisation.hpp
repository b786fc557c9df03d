// Per-point stencil quantities of the WLS operators (thesis §3.1-3.2):
// Shepard weight sum omega_i (3.2), renormalisation tensor B_i (3.9), offset vector o_i
// (3.12), the renormalised offset B_i o_i used by the sum Laplacian (3.36) and the
// neighbourhood volume (3.46).
#pragma once

#include "greenwater/kernels/neighbour_loop.hpp"
#include "greenwater/small_tensor.hpp"

namespace gw {

template <int Dim, class Real>
struct StencilView {
  Mat<Dim, Real>* renormalisation = nullptr;  // B_i
  Vec<Dim, Real>* offset = nullptr;           // o_i
  Vec<Dim, Real>* renormalised_offset = nullptr;  // B_i o_i
  Real* inverse_weight_sum = nullptr;         // 1 / omega_i
  std::uint8_t* quality = nullptr;            // StencilFlag
  Real* weight = nullptr;                     // W(r_ij / h) per neighbour-list entry (optional)
};

template <int Dim, class Real>
struct ConstStencilView {
  const Mat<Dim, Real>* renormalisation = nullptr;
  const Vec<Dim, Real>* offset = nullptr;
  const Vec<Dim, Real>* renormalised_offset = nullptr;
  const Real* inverse_weight_sum = nullptr;
  const std::uint8_t* quality = nullptr;
  const Real* weight = nullptr;  // W(r_ij / h) per neighbour-list entry, or null (evaluated in the loop)
};

template <int Dim, class Real>
ConstStencilView<Dim, Real> as_const(const StencilView<Dim, Real>& s) {
  return {s.renormalisation, s.offset, s.renormalised_offset, s.inverse_weight_sum, s.quality, s.weight};
}

/// eqs. (3.1)-(3.3), (3.9), (3.12) for one point, weighting function K.
template <int Dim, class Real, class K>
struct RenormaliseKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  StencilView<Dim, Real> out;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    Real omega(0);
    Mat<Dim, Real> moment = Mat<Dim, Real>::Zero();
    Vec<Dim, Real> o = Vec<Dim, Real>::Zero();
    const Index begin = nb.offsets[i], end = nb.offsets[i + 1];
    for (Index k = begin; k < end; ++k) {
      const Vec<Dim, Real> xij = x[nb.indices[k]] - xi;
      const Real w = K::w(xij.norm() * inv_radius);
      if (out.weight) out.weight[k] = w;  // cached for the operators that follow
      omega += w;
      moment += w * (xij * xij.transpose());
      o += w * xij;
    }
    if (!(omega > Real(0))) {
      out.renormalisation[i].setZero();
      out.offset[i].setZero();
      out.renormalised_offset[i].setZero();
      out.inverse_weight_sum[i] = Real(0);
      out.quality[i] = stencil_isolated;
      return;
    }
    const Real inv_omega = Real(1) / omega;
    moment *= inv_omega;  // sum psi_ij x_ij x_ij^T
    o *= inv_omega;       // (3.12)
    Mat<Dim, Real> b;
    out.quality[i] = guarded_inverse<Dim, Real>(moment, b);  // (3.9)
    out.renormalisation[i] = b;
    out.offset[i] = o;
    out.renormalised_offset[i] = b * o;
    out.inverse_weight_sum[i] = inv_omega;
  }
};

/// Non-dimensional neighbourhood volume, eq. (3.46): V~_i = sum_j (1 - x_ij . B_i o_i).
template <int Dim, class Real>
struct NeighbourhoodVolumeKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  const Vec<Dim, Real>* renormalised_offset;
  Real* out;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Vec<Dim, Real> bo = renormalised_offset[i];
    Real v(0);
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index, const Vec<Dim, Real>& xij, Real) { v += Real(1) - xij.dot(bo); });
    out[i] = v;
  }
};

}  // namespace gw
