// The thesis's meshless Laplacians (§3.3.2) and the SPH (Brookshaw) baseline, one kernel each.
//
// Notation: x_ij = x_j - x_i, f_ij = f_j - f_i, s_ij = (x_ij,1^2, ..., x_ij,d^2),
// psi_ij = W_ij / omega_i (3.1). Weight sums that appear in a numerator and a denominator
// (or in a tensor and its inverse) are left unnormalised: the normalisation cancels.
// Each kernel writes a StencilFlag for the point (isolated / ill-conditioned inverse).
#pragma once

#include "greenwater/kernels/first_derivatives.hpp"

namespace gw {

/// The Laplacian variants; see each kernel for the equation.
enum class LaplacianVariant : int { naive = 0, sum, basic_inverse, full_inverse, sph, count };

template <int Dim, class Real>
GW_HOST_DEVICE inline Vec<Dim, Real> squares(const Vec<Dim, Real>& v) {
  return v.cwiseProduct(v);
}

/// Naive version, eq. (3.30): 2d sum_j psi_ij / r_ij^2 (f_ij - x_ij . <grad f>_i),
/// psi from the Laplacian weighting KL, the gradient precomputed with its own weighting.
template <int Dim, class Real, class KL>
struct NaiveLaplacianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  StridedSpan<const Real> f;
  const Vec<Dim, Real>* gradient;
  StridedSpan<Real> out;
  std::uint8_t* quality;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Vec<Dim, Real> g = gradient[i];
    const Real fi = f[i];
    Real omega(0), s(0);
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index j, const Vec<Dim, Real>& xij, Real r) {
      if (r > Real(0)) {  // coincident points carry no second-derivative information
        const Real w = KL::w(r * inv_radius);
        omega += w;
        s += w * (f[j] - fi - xij.dot(g)) / (r * r);
      }
    });
    if (omega > Real(0)) {
      out[i] = Real(2 * Dim) * s / omega;
      quality[i] = stencil_ok;
    } else {
      out[i] = Real(0);
      quality[i] = stencil_isolated;
    }
  }
};

/// Sum version, eq. (3.36):
///   2d sum_j psi_ij f_ij (1 - x_ij . B_i o_i) / sum_j psi_ij r_ij^2 (1 - x_ij . B_i o_i),
/// with B_i o_i from the same weighting K (a single function, the thesis pairs it with (5.6)).
/// Both sums are linear in B_i o_i, so they are gathered in the same neighbour pass as the
/// moments that give B_i (3.9) and o_i (3.12): one weight evaluation per neighbour.
template <int Dim, class Real, class K>
struct SumLaplacianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  StridedSpan<const Real> f;
  StridedSpan<Real> out;
  std::uint8_t* quality;
  const Real* weight = nullptr;  // K's cached W(r_ij / h) per list entry (renormalisation.hpp), or null

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Real fi = f[i];
    Mat<Dim, Real> moment = Mat<Dim, Real>::Zero();
    Vec<Dim, Real> o = Vec<Dim, Real>::Zero(), fx = Vec<Dim, Real>::Zero(), r2x = Vec<Dim, Real>::Zero();
    Real sf(0), sr2(0);
    for_each_weighted_neighbour<Dim, Real, K>(nb, x, i, xi, weight, inv_radius, [&](Index j, const Vec<Dim, Real>& xij, Real r, Real w) {
      const Real wf = w * (f[j] - fi);
      const Real wr2 = w * r * r;
      moment += w * (xij * xij.transpose());
      o += w * xij;
      sf += wf;
      fx += wf * xij;
      sr2 += wr2;
      r2x += wr2 * xij;
    });
    Mat<Dim, Real> b;
    const std::uint8_t flag = guarded_inverse<Dim, Real>(moment, b);
    const Vec<Dim, Real> bo = b * o;  // the normalisation by omega_i cancels in B_i o_i
    const Real num = sf - bo.dot(fx);
    const Real den = sr2 - bo.dot(r2x);
    if (den > Real(0)) {
      out[i] = Real(2 * Dim) * num / den;
      quality[i] = flag;
    } else {
      out[i] = Real(0);
      quality[i] = nb.offsets[i + 1] > nb.offsets[i] ? stencil_degenerate : stencil_isolated;
    }
  }
};

/// The sum version (3.36) of every component of a vector field in one neighbour pass: the
/// moments, B_i o_i and the radial sums are shared, only sum_j psi_ij u_ij and its first moment
/// are per component (the viscous term of (3.77) needs all d components). Same flags and the
/// same values as SumLaplacianKernel on each component.
template <int Dim, class Real, class K>
struct SumVectorLaplacianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  const Vec<Dim, Real>* u;
  Vec<Dim, Real>* out;
  std::uint8_t* quality;
  const Real* weight = nullptr;  // K's cached W(r_ij / h) per list entry (renormalisation.hpp), or null

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Vec<Dim, Real> ui = u[i];
    Mat<Dim, Real> moment = Mat<Dim, Real>::Zero(), ux = Mat<Dim, Real>::Zero();
    Vec<Dim, Real> o = Vec<Dim, Real>::Zero(), su = Vec<Dim, Real>::Zero(), r2x = Vec<Dim, Real>::Zero();
    Real sr2(0);
    for_each_weighted_neighbour<Dim, Real, K>(nb, x, i, xi, weight, inv_radius, [&](Index j, const Vec<Dim, Real>& xij, Real r, Real w) {
      const Vec<Dim, Real> wu = w * (u[j] - ui);
      const Real wr2 = w * r * r;
      moment += w * (xij * xij.transpose());
      o += w * xij;
      su += wu;
      ux += xij * wu.transpose();  // column a: sum_j psi_ij u_ij,a x_ij
      sr2 += wr2;
      r2x += wr2 * xij;
    });
    Mat<Dim, Real> b;
    const std::uint8_t flag = guarded_inverse<Dim, Real>(moment, b);
    const Vec<Dim, Real> bo = b * o;
    const Real den = sr2 - bo.dot(r2x);
    if (den > Real(0)) {
      for (int a = 0; a < Dim; ++a) out[i][a] = Real(2 * Dim) * (su[a] - bo.dot(ux.col(a))) / den;
      quality[i] = flag;
    } else {
      out[i] = Vec<Dim, Real>::Zero();
      quality[i] = nb.offsets[i + 1] > nb.offsets[i] ? stencil_degenerate : stencil_isolated;
    }
  }
};

/// Basic inversion version, eqs. (3.43)-(3.44):
///   l_i = B~_i sum_j 2 psi_ij s_ij (f_ij - x_ij . <grad f>_i),  <lap f>_i = I . l_i,
///   B~_i = (sum_j psi_ij s_ij s_ij^T)^-1.
template <int Dim, class Real, class KL>
struct BasicInverseLaplacianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  StridedSpan<const Real> f;
  const Vec<Dim, Real>* gradient;
  StridedSpan<Real> out;
  std::uint8_t* quality;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Vec<Dim, Real> g = gradient[i];
    const Real fi = f[i];
    Mat<Dim, Real> m = Mat<Dim, Real>::Zero();
    Vec<Dim, Real> rhs = Vec<Dim, Real>::Zero();
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index j, const Vec<Dim, Real>& xij, Real r) {
      const Real w = KL::w(r * inv_radius);
      const Vec<Dim, Real> s = squares(xij);
      m += w * (s * s.transpose());
      rhs += (Real(2) * w * (f[j] - fi - xij.dot(g))) * s;
    });
    Mat<Dim, Real> b;
    quality[i] = guarded_inverse<Dim, Real>(m, b);
    out[i] = (b * rhs).sum();
  }
};

/// Full inversion version, eqs. (3.38)-(3.40):
///   q_ij = s_ij - C_i B_i x_ij with C_i = sum_k psi_ik s_ik x_ik^T (gradient weighting KG),
///   B^_i = (sum_j psi_ij q_ij q_ij^T)^-1 (Laplacian weighting KL),
///   <lap f>_i = I . B^_i sum_j 2 psi_ij q_ij (f_ij - x_ij . <grad f>_i).
template <int Dim, class Real, class KG, class KL>
struct FullInverseLaplacianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  ConstStencilView<Dim, Real> gradient_stencil;  // B_i, 1/omega_i of KG
  StridedSpan<const Real> f;
  const Vec<Dim, Real>* gradient;
  StridedSpan<Real> out;
  std::uint8_t* quality;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Vec<Dim, Real> g = gradient[i];
    const Real fi = f[i];
    Mat<Dim, Real> c = Mat<Dim, Real>::Zero();
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index, const Vec<Dim, Real>& xij, Real r) {
      c += KG::w(r * inv_radius) * (squares(xij) * xij.transpose());
    });
    const Mat<Dim, Real> cb = (c * gradient_stencil.inverse_weight_sum[i]) * gradient_stencil.renormalisation[i];
    Mat<Dim, Real> m = Mat<Dim, Real>::Zero();
    Vec<Dim, Real> rhs = Vec<Dim, Real>::Zero();
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index j, const Vec<Dim, Real>& xij, Real r) {
      const Real w = KL::w(r * inv_radius);
      const Vec<Dim, Real> q = squares(xij) - cb * xij;  // (3.38)
      m += w * (q * q.transpose());
      rhs += (Real(2) * w * (f[j] - fi - xij.dot(g))) * q;
    });
    Mat<Dim, Real> b;
    quality[i] = guarded_inverse<Dim, Real>(m, b);  // (3.39)
    out[i] = (b * rhs).sum();                      // (3.40)
  }
};

/// SPH number density n_i = sum_j W_ij including the point itself, for the SPH particle volume.
template <int Dim, class Real, class K>
struct NumberDensityKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  Real* out;
  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    Real n = K::w(Real(0));
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index, const Vec<Dim, Real>&, Real r) { n += K::w(r * inv_radius); });
    out[i] = n;
  }
};

/// SPH Laplacian of Brookshaw (1985), the baseline of §5.1.1:
///   <lap f>_i = 2 sum_j V_j (f_i - f_j) (x_i - x_j) . grad_i W_ij / r_ij^2
///             = -2 sum_j V_j f_ij W'(r_ij) / r_ij,
/// with particle volume V_j = 1 / (sigma n_j): the kernel's normalisation sigma cancels, so
/// the operator needs neither the point spacing nor an absolute kernel scale.
template <int Dim, class Real, class K>
struct SphLaplacianKernel {
  const Vec<Dim, Real>* x;
  NeighbourView nb;
  Real inv_radius;
  const Real* number_density;
  StridedSpan<const Real> f;
  StridedSpan<Real> out;
  std::uint8_t* quality;

  GW_HOST_DEVICE void operator()(Index i) const {
    const Vec<Dim, Real> xi = x[i];
    const Real fi = f[i];
    Real s(0);
    for_each_neighbour<Dim, Real>(nb, x, i, xi, [&](Index j, const Vec<Dim, Real>&, Real r) {
      if (r > Real(0)) {
        const Real dwdr = K::dw(r * inv_radius) * inv_radius;
        s += (f[j] - fi) * dwdr / (r * number_density[j]);
      }
    });
    out[i] = Real(-2) * s;
    quality[i] = nb.offsets[i + 1] > nb.offsets[i] ? stencil_ok : stencil_isolated;
  }
};

}  // namespace gw
