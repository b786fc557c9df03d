// Preconditioned conjugate gradients (Hestenes & Stiefel), for symmetric positive definite A
// (appendix D). A non-positive p^T A p is reported as a breakdown: A is not SPD.
#pragma once

#include "greenwater/krylov/common.hpp"

namespace gw::krylov {

template <class Op, class Pre, class Real>
Result cg(const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  const Index n = a.size();
  using B = backend_of_t<Op>;
  Result res;
  Monitor<Op, Real> mon(a, b, c, res);
  std::vector<Real> r(n), z(n), p(n), q(n);
  double rnorm = residual(a, b, x, r.data());
  res.applications += 1;
  if (mon.relative(rnorm) <= c.tolerance) return mon.finish(Status::converged, x);
  m.apply(r.data(), z.data());
  copy<B>(n, z.data(), p.data());
  double rz = dot<B>(n, r.data(), z.data());
  for (int k = 0; k < c.max_iterations; ++k) {
    apply_counted(a, p.data(), q.data(), res);
    const double pq = dot<B>(n, p.data(), q.data());
    if (!(pq > 0.0)) return mon.finish(Status::breakdown, x, "p^T A p <= 0: the operator is not positive definite");
    const double alpha = rz / pq;
    axpby<B>(n, alpha, p.data(), 1.0, x);
    axpby<B>(n, -alpha, q.data(), 1.0, r.data());
    rnorm = norm<B>(n, r.data());
    if (!mon.record(mon.relative(rnorm), x)) return mon.finish(Status::not_finite, x);
    if (mon.relative(rnorm) <= c.tolerance) return mon.finish(Status::converged, x);
    m.apply(r.data(), z.data());
    const double rz_new = dot<B>(n, r.data(), z.data());
    axpby<B>(n, 1.0, z.data(), rz_new / rz, p.data());
    rz = rz_new;
  }
  return mon.finish(Status::max_iterations, x);
}

}  // namespace gw::krylov
