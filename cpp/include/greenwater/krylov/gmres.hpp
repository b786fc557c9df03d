// Restarted GMRES(m) (Saad & Schultz 1986), right-preconditioned, modified Gram-Schmidt
// Arnoldi with Givens rotations (appendix D). One operator application per iteration.
#pragma once

#include <cmath>

#include "greenwater/krylov/common.hpp"

namespace gw::krylov {

template <class Op, class Pre, class Real>
Result gmres(const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  const Index n = a.size();
  using B = backend_of_t<Op>;
  const int mr = c.restart > 0 ? c.restart : 50;
  Result res;
  Monitor<Op, Real> mon(a, b, c, res);
  std::vector<std::vector<Real>> v(static_cast<std::size_t>(mr) + 1, std::vector<Real>(n));
  std::vector<Real> w(n), z(n), xk;
  std::vector<double> h(static_cast<std::size_t>((mr + 1) * mr)), cs(mr), sn(mr), g(mr + 1), y(mr);
  auto H = [&](int i, int j) -> double& { return h[static_cast<std::size_t>(i * mr + j)]; };
  // x0 + M^-1 V_k y_k for the first k Arnoldi vectors: the current iterate
  auto form = [&](int k, Real* out) {
    for (int i = k - 1; i >= 0; --i) {  // back substitution H y = g
      double s = g[i];
      for (int j = i + 1; j < k; ++j) s -= H(i, j) * y[j];
      y[i] = s / H(i, i);
    }
    std::fill(w.begin(), w.end(), Real(0));
    for (int j = 0; j < k; ++j) axpby<B>(n, y[j], v[j].data(), 1.0, w.data());
    m.apply(w.data(), z.data());
    axpby<B>(n, 1.0, z.data(), 1.0, out);
  };
  int total = 0;
  double beta = residual(a, b, x, v[0].data());
  res.applications += 1;
  if (mon.relative(beta) <= c.tolerance) return mon.finish(Status::converged, x);
  while (total < c.max_iterations) {
    axpby<B>(n, 0.0, v[0].data(), 1.0 / beta, v[0].data());
    std::fill(g.begin(), g.end(), 0.0);
    g[0] = beta;
    int k = 0;
    bool done = false;
    for (; k < mr && total < c.max_iterations; ++k, ++total) {
      m.apply(v[k].data(), z.data());
      apply_counted(a, z.data(), v[k + 1].data(), res);
      for (int i = 0; i <= k; ++i) {  // modified Gram-Schmidt
        H(i, k) = dot<B>(n, v[k + 1].data(), v[i].data());
        axpby<B>(n, -H(i, k), v[i].data(), 1.0, v[k + 1].data());
      }
      const double hk = norm<B>(n, v[k + 1].data());
      for (int i = 0; i < k; ++i) {  // previous rotations
        const double t = cs[i] * H(i, k) + sn[i] * H(i + 1, k);
        H(i + 1, k) = -sn[i] * H(i, k) + cs[i] * H(i + 1, k);
        H(i, k) = t;
      }
      const double d = std::hypot(H(k, k), hk);
      if (d == 0.0) return mon.finish(Status::breakdown, x, "Arnoldi breakdown with a singular Hessenberg matrix");
      cs[k] = H(k, k) / d;
      sn[k] = hk / d;
      H(k, k) = d;
      g[k + 1] = -sn[k] * g[k];
      g[k] = cs[k] * g[k];
      const double rel = mon.relative(std::abs(g[k + 1]));
      if (mon.wants_error()) {
        xk.assign(x, x + n);
        form(k + 1, xk.data());
        if (!mon.record(rel, xk.data())) return mon.finish(Status::not_finite, x);
      } else if (!mon.record(rel, nullptr)) {
        return mon.finish(Status::not_finite, x);
      }
      if (rel <= c.tolerance || hk == 0.0) {
        ++k;
        ++total;
        done = true;
        break;
      }
      axpby<B>(n, 0.0, v[k + 1].data(), 1.0 / hk, v[k + 1].data());
    }
    form(k, x);
    if (done) return mon.finish(Status::converged, x);
    beta = residual(a, b, x, v[0].data());  // restart from the true residual
    res.applications += 1;
    if (mon.relative(beta) <= c.tolerance) return mon.finish(Status::converged, x);
  }
  return mon.finish(Status::max_iterations, x);
}

}  // namespace gw::krylov
