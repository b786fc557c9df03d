// Krylov solvers for A x = b (thesis §4.2.4, appendix D), all against the same Operator and
// Preconditioner concepts (krylov/common.hpp), and a run-time choice among them.
#pragma once

#include <stdexcept>
#include <string>

#include "greenwater/krylov/bicgstab.hpp"
#include "greenwater/krylov/cg.hpp"
#include "greenwater/krylov/gmres.hpp"
#include "greenwater/krylov/method.hpp"
#include "greenwater/krylov/qmrcgstab.hpp"
#include "greenwater/krylov/tfqmr.hpp"

namespace gw::krylov {

template <class Op, class Pre, class Real>
Result solve_once(Method method, const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  switch (method) {
    case Method::cg: return cg(a, m, b, x, c);
    case Method::bicgstab: return bicgstab(a, m, b, x, c);
    case Method::gmres: return gmres(a, m, b, x, c);
    case Method::tfqmr: return tfqmr(a, m, b, x, c);
    case Method::qmrcgstab: return qmrcgstab(a, m, b, x, c);
  }
  throw std::invalid_argument("unknown solver");
}

/// Solves with `method`; a Lanczos breakdown of BiCGStab, TFQMR or QMRCGStab (the shadow
/// residual r0 becoming orthogonal to the residual, which happens e.g. when Jacobi solves the
/// Dirichlet rows exactly in the first step) restarts the method from the current iterate
/// with a new shadow residual, up to `max_restarts` times within the iteration budget.
template <class Op, class Pre, class Real>
Result solve(Method method, const Op& a, const Pre& m, const Real* b, Real* x, const Control& c, int max_restarts = 10) {
  Result total = solve_once(method, a, m, b, x, c);
  int restarts = 0;
  while (total.status == Status::breakdown && method != Method::cg && restarts < max_restarts &&
         total.iterations < c.max_iterations) {
    Control rest = c;
    rest.max_iterations = c.max_iterations - total.iterations;
    Result r = solve_once(method, a, m, b, x, rest);
    ++restarts;
    total.status = r.status;
    total.residual = r.residual;
    total.message = r.message + " (after " + std::to_string(restarts) + " restart" + (restarts > 1 ? "s" : "") + ")";
    total.iterations += r.iterations;
    total.applications += r.applications;
    total.residual_history.insert(total.residual_history.end(), r.residual_history.begin(), r.residual_history.end());
    total.error_history.insert(total.error_history.end(), r.error_history.begin(), r.error_history.end());
  }
  return total;
}

}  // namespace gw::krylov
