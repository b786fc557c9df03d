// Renormalised first-derivative operators (thesis §3.2): the WLS gradient (3.10), the
// Jacobian of a vector field (3.10 per component), divergence (3.23) and curl (3.25), and
// Shepard interpolation (3.4). In every one B_i x_ij acts as the discrete nabla.
#pragma once

#include "greenwater/kernels/renormalisation.hpp"

namespace gw {

/// <grad f>_i = B_i sum_j psi_ij f_ij x_ij, eq. (3.10).
template <int Dim, class Real, class K>
struct GradientKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  ConstStencilView<Dim, Real> st;
  StridedSpan<const Real> f;
  Vec<Dim, Real>* out;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Real fi = f[i];
    Vec<Dim, Real> s = Vec<Dim, Real>::Zero();
    for_each_weighted_neighbour<Dim, Real, K>(nb, x, i, xi, st.weight, inv_radius,
                                              [&](Index j, const Vec<Dim, Real>& xij, Real, Real w) { s += (w * (f[j] - fi)) * xij; });
    out[i] = st.renormalisation[i] * (s * st.inverse_weight_sum[i]);
  }
};

/// J_i[a][b] = d u_a / d x_b = (sum_j psi_ij u_ij x_ij^T) B_i, eq. (3.10) for each component a.
template <int Dim, class Real, class K>
GW_HOST_DEVICE inline Mat<Dim, Real> jacobian_at(const Vec<Dim, Real>* x, const NeighbourView& nb, Real inv_radius,
                                                 const ConstStencilView<Dim, Real>& st, const Vec<Dim, Real>* u,
                                                 Index i) {
  const Vec<Dim, Real> xi = x[i];
  const Vec<Dim, Real> ui = u[i];
  Mat<Dim, Real> g = Mat<Dim, Real>::Zero();
  for_each_weighted_neighbour<Dim, Real, K>(nb, x, i, xi, st.weight, inv_radius,
                                            [&](Index j, const Vec<Dim, Real>& xij, Real, Real w) { g += w * ((u[j] - ui) * xij.transpose()); });
  return (g * st.inverse_weight_sum[i]) * st.renormalisation[i];
}

template <int Dim, class Real, class K>
struct JacobianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  ConstStencilView<Dim, Real> st;
  const Vec<Dim, Real>* u;
  Mat<Dim, Real>* out;
  GW_HOST_DEVICE void operator()(Index i) const { out[i] = jacobian_at<Dim, Real, K>(x, nb, inv_radius, st, u, i); }
};

/// <div u>_i = sum_j psi_ij B_i x_ij . u_ij, eq. (3.23) (the trace of the Jacobian).
template <int Dim, class Real, class K>
struct DivergenceKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  ConstStencilView<Dim, Real> st;
  const Vec<Dim, Real>* u;
  Real* out;
  GW_HOST_DEVICE void operator()(Index i) const { out[i] = jacobian_at<Dim, Real, K>(x, nb, inv_radius, st, u, i).trace(); }
};

/// <curl u>_i = sum_j psi_ij B_i x_ij x u_ij, eq. (3.25); in 2D the out-of-plane component.
template <class Real>
GW_HOST_DEVICE inline Real curl_from_jacobian(const Mat<2, Real>& j) { return j(1, 0) - j(0, 1); }
template <class Real>
GW_HOST_DEVICE inline Vec<3, Real> curl_from_jacobian(const Mat<3, Real>& j) {
  return Vec<3, Real>(j(2, 1) - j(1, 2), j(0, 2) - j(2, 0), j(1, 0) - j(0, 1));
}

template <int Dim, class Real, class K>
struct CurlKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  ConstStencilView<Dim, Real> st;
  const Vec<Dim, Real>* u;
  Curl<Dim, Real>* out;
  GW_HOST_DEVICE void operator()(Index i) const {
    out[i] = curl_from_jacobian(jacobian_at<Dim, Real, K>(x, nb, inv_radius, st, u, i));
  }
};

/// Shepard interpolation at arbitrary locations, eqs. (3.1)-(3.4). `nb` lists, for each query
/// location q, the cloud points within the radius. Locations without any are set to NaN
/// (there is no information there) and flagged in `quality`.
template <int Dim, class Real, class K>
struct InterpolateKernel {
  const Vec<Dim, Real>* x;  // cloud
  const Vec<Dim, Real>* at; // query locations
  NeighbourView nb;
  Real inv_radius;
  StridedSpan<const Real> f;
  StridedSpan<Real> out;
  std::uint8_t* quality;

  GW_HOST_DEVICE void operator()(Index q) const {
    const Vec<Dim, Real> xq = at[q];
    Real omega(0), s(0);
    for_each_neighbour<Dim, Real>(nb, x, q, xq, [&](Index j, const Vec<Dim, Real>&, Real r) {
      const Real w = K::w(r * inv_radius);
      omega += w;
      s += w * f[j];
    });
    if (omega > Real(0)) {
      out[q] = s / omega;
      quality[q] = stencil_ok;
    } else {
      out[q] = std::numeric_limits<Real>::quiet_NaN();
      quality[q] = stencil_isolated;
    }
  }
};

}  // namespace gw
