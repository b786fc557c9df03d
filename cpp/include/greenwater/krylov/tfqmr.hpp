// Transpose-free QMR (Freund 1993; Saad, Iterative Methods, algorithm 7.8), right-
// preconditioned: the Krylov space of A M^-1, the iterate x = x0 + M^-1 y. One operator
// application per half step; an iteration here is two half steps (as BiCGStab's two products).
// The quasi-residual bound tau sqrt(m + 1) is monitored; the true residual confirms convergence.
#pragma once

#include <cmath>

#include "greenwater/krylov/common.hpp"

namespace gw::krylov {

template <class Op, class Pre, class Real>
Result tfqmr(const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  const Index n = a.size();
  using B = backend_of_t<Op>;
  Result res;
  Monitor<Op, Real> mon(a, b, c, res);
  std::vector<Real> r0(n), w(n), u(n), au(n), v(n), d(n, Real(0)), tmp(n), mu(n);
  const double r0norm = residual(a, b, x, r0.data());
  res.applications += 1;
  if (mon.relative(r0norm) <= c.tolerance) return mon.finish(Status::converged, x);
  copy<B>(n, r0.data(), w.data());
  copy<B>(n, r0.data(), u.data());
  // A M^-1 u, with M^-1 u kept in mu (the directions d live in the preconditioned space)
  auto apply_amu = [&](const Real* in, Real* out, Real* min) {
    m.apply(in, min);
    apply_counted(a, min, out, res);
  };
  apply_amu(u.data(), au.data(), mu.data());
  copy<B>(n, au.data(), v.data());
  double tau = r0norm, theta = 0.0, eta = 0.0, alpha = 0.0;
  double rho = dot<B>(n, r0.data(), r0.data());
  const double scale = rho;
  for (int mstep = 0; 2 * res.iterations < 2 * c.max_iterations; ++mstep) {
    if (mstep % 2 == 0) {
      const double vr = dot<B>(n, v.data(), r0.data());
      if (negligible(vr, scale)) return mon.finish(Status::breakdown, x, "(v, r0) vanished");
      alpha = rho / vr;
    }
    axpby<B>(n, -alpha, au.data(), 1.0, w.data());                  // w -= alpha A M^-1 u_m
    axpby<B>(n, 1.0, mu.data(), (theta * theta / alpha) * eta, d.data());  // d = M^-1 u_m + (theta^2/alpha) eta d
    theta = norm<B>(n, w.data()) / tau;
    const double cc = 1.0 / std::sqrt(1.0 + theta * theta);
    tau = tau * theta * cc;
    eta = cc * cc * alpha;
    axpby<B>(n, eta, d.data(), 1.0, x);
    if (mstep % 2 == 0) {
      axpby<B>(n, -alpha, v.data(), 1.0, u.data());  // u_{m+1} = u_m - alpha v_m
      apply_amu(u.data(), au.data(), mu.data());
    } else {
      const double rho_new = dot<B>(n, w.data(), r0.data());
      if (negligible(rho_new, scale)) return mon.finish(Status::breakdown, x, "rho = (w, r0) vanished");
      const double beta = rho_new / rho;
      rho = rho_new;
      // v = A M^-1 u_new + beta (A M^-1 u + beta v), u_new = w + beta u
      axpby<B>(n, beta, au.data(), beta * beta, v.data());  // v = beta au + beta^2 v
      axpby<B>(n, 1.0, w.data(), beta, u.data());
      apply_amu(u.data(), au.data(), mu.data());
      axpby<B>(n, 1.0, au.data(), 1.0, v.data());
      const double bound = mon.relative(tau * std::sqrt(double(mstep + 2)));
      if (!mon.record(bound, x)) return mon.finish(Status::not_finite, x);
      if (bound <= c.tolerance && mon.true_residual(x) <= c.tolerance) return mon.finish(Status::converged, x);
    }
    if (!std::isfinite(tau)) return mon.finish(Status::not_finite, x);
  }
  return mon.finish(Status::max_iterations, x);
}

}  // namespace gw::krylov
