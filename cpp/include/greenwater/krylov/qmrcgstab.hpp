// QMRCGStab (Chan, Gallopoulos, Simoncini, Szeto & Tong 1994): BiCGStab with two
// quasi-minimisation steps a iteration for a smoother residual, right-preconditioned
// (appendix D). Two operator applications per iteration; the quasi-residual bound is
// monitored and the true residual confirms convergence.
#pragma once

#include <cmath>

#include "greenwater/krylov/common.hpp"

namespace gw::krylov {

template <class Op, class Pre, class Real>
Result qmrcgstab(const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  const Index n = a.size();
  using B = backend_of_t<Op>;
  Result res;
  Monitor<Op, Real> mon(a, b, c, res);
  std::vector<Real> r(n), r0(n), p(n, Real(0)), v(n, Real(0)), ph(n), s(n), sh(n), t(n), d(n, Real(0));
  double rnorm = residual(a, b, x, r.data());
  res.applications += 1;
  if (mon.relative(rnorm) <= c.tolerance) return mon.finish(Status::converged, x);
  copy<B>(n, r.data(), r0.data());
  const double scale = rnorm * rnorm;
  double rho = 1.0, alpha = 1.0, omega = 1.0, tau = rnorm, theta = 0.0, eta = 0.0;
  for (int k = 0; k < c.max_iterations; ++k) {
    const double rho_new = dot<B>(n, r0.data(), r.data());
    if (negligible(rho_new, scale)) return mon.finish(Status::breakdown, x, "rho = (r0, r) vanished");
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    bicg_direction<B>(n, r.data(), v.data(), beta, omega, p.data());
    m.apply(p.data(), ph.data());
    apply_counted(a, ph.data(), v.data(), res);
    const double r0v = dot<B>(n, r0.data(), v.data());
    if (negligible(r0v, scale)) return mon.finish(Status::breakdown, x, "(r0, A p) vanished");
    alpha = rho / r0v;
    copy<B>(n, r.data(), s.data());
    axpby<B>(n, -alpha, v.data(), 1.0, s.data());
    // first quasi-minimisation
    const double theta1 = norm<B>(n, s.data()) / tau;
    double cc = 1.0 / std::sqrt(1.0 + theta1 * theta1);
    const double tau1 = tau * theta1 * cc;
    const double eta1 = cc * cc * alpha;
    axpby<B>(n, 1.0, ph.data(), theta * theta * eta / alpha, d.data());  // d~ = M^-1 p + (theta^2 eta / alpha) d
    axpby<B>(n, eta1, d.data(), 1.0, x);
    // BiCGStab stabilisation step
    m.apply(s.data(), sh.data());
    apply_counted(a, sh.data(), t.data(), res);
    const double tt = dot<B>(n, t.data(), t.data());
    if (negligible(tt, scale)) {  // s = 0: x~ solves the system
      mon.record(mon.relative(norm<B>(n, s.data())), x);
      return mon.finish(Status::converged, x);
    }
    omega = dot<B>(n, s.data(), t.data()) / tt;
    if (negligible(omega, 1.0)) return mon.finish(Status::breakdown, x, "omega vanished (stagnation)");
    copy<B>(n, s.data(), r.data());
    axpby<B>(n, -omega, t.data(), 1.0, r.data());
    // second quasi-minimisation
    theta = norm<B>(n, r.data()) / tau1;
    cc = 1.0 / std::sqrt(1.0 + theta * theta);
    tau = tau1 * theta * cc;
    eta = cc * cc * omega;
    axpby<B>(n, 1.0, sh.data(), theta1 * theta1 * eta1 / omega, d.data());  // d = M^-1 s + (theta1^2 eta1 / omega) d~
    axpby<B>(n, eta, d.data(), 1.0, x);
    const double bound = mon.relative(tau * std::sqrt(2.0 * (k + 1) + 1.0));
    if (!mon.record(bound, x)) return mon.finish(Status::not_finite, x);
    if (bound <= c.tolerance && mon.true_residual(x) <= c.tolerance) return mon.finish(Status::converged, x);
  }
  return mon.finish(Status::max_iterations, x);
}

}  // namespace gw::krylov
