// Right-preconditioned BiCGStab (van der Vorst 1992), algorithms D.1/D.2 of the thesis.
#pragma once

#include "greenwater/krylov/common.hpp"

namespace gw::krylov {

template <class Op, class Pre, class Real>
Result bicgstab(const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  const Index n = a.size();
  using B = backend_of_t<Op>;
  Result res;
  Monitor<Op, Real> mon(a, b, c, res);
  std::vector<Real> r(n), r0(n), p(n, Real(0)), v(n, Real(0)), ph(n), s(n), sh(n), t(n);
  double rnorm = residual(a, b, x, r.data());
  res.applications += 1;
  if (mon.relative(rnorm) <= c.tolerance) return mon.finish(Status::converged, x);
  copy<B>(n, r.data(), r0.data());  // shadow residual
  const double scale = rnorm * rnorm;
  double rho = 1.0, alpha = 1.0, omega = 1.0;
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
    const double snorm = norm<B>(n, s.data());
    if (mon.relative(snorm) <= c.tolerance) {  // half step suffices
      axpby<B>(n, alpha, ph.data(), 1.0, x);
      mon.record(mon.relative(snorm), x);
      return mon.finish(Status::converged, x);
    }
    m.apply(s.data(), sh.data());
    apply_counted(a, sh.data(), t.data(), res);
    const double tt = dot<B>(n, t.data(), t.data());
    if (negligible(tt, scale)) return mon.finish(Status::breakdown, x, "A s vanished");
    omega = dot<B>(n, t.data(), s.data()) / tt;
    if (negligible(omega, 1.0)) return mon.finish(Status::breakdown, x, "omega vanished (stagnation)");
    {
      Real* xp = x;
      const Real* a1 = ph.data();
      const Real* a2 = sh.data();
      const Real al = Real(alpha), om = Real(omega);
      parallel_for_streaming(B{}, n, [=] GW_HOST_DEVICE(Index i) { xp[i] += al * a1[i] + om * a2[i]; });
    }
    copy<B>(n, s.data(), r.data());
    axpby<B>(n, -omega, t.data(), 1.0, r.data());
    rnorm = norm<B>(n, r.data());
    if (!mon.record(mon.relative(rnorm), x)) return mon.finish(Status::not_finite, x);
    if (mon.relative(rnorm) <= c.tolerance) return mon.finish(Status::converged, x);
  }
  return mon.finish(Status::max_iterations, x);
}

}  // namespace gw::krylov
