// Krylov solvers for A x = b (thesis §4.2.4, appendix D), all against the same Operator and
// Preconditioner concepts (krylov/common.hpp), and a run-time choice among them.
#pragma once

#include <stdexcept>
#include <string>

#include "greenwater/krylov/bicgstab.hpp"
#include "greenwater/krylov/cg.hpp"
#include "greenwater/krylov/gmres.hpp"
#include "greenwater/krylov/qmrcgstab.hpp"
#include "greenwater/krylov/tfqmr.hpp"

namespace gw::krylov {

enum class Method { cg, bicgstab, gmres, tfqmr, qmrcgstab };

inline Method parse_method(const std::string& name) {
  if (name == "cg") return Method::cg;
  if (name == "bicgstab") return Method::bicgstab;
  if (name == "gmres") return Method::gmres;
  if (name == "tfqmr") return Method::tfqmr;
  if (name == "qmrcgstab") return Method::qmrcgstab;
  throw std::invalid_argument("unknown solver '" + name + "'; choose one of: cg, bicgstab, gmres, tfqmr, qmrcgstab");
}

template <class Op, class Pre, class Real>
Result solve(Method method, const Op& a, const Pre& m, const Real* b, Real* x, const Control& c) {
  switch (method) {
    case Method::cg: return cg(a, m, b, x, c);
    case Method::bicgstab: return bicgstab(a, m, b, x, c);
    case Method::gmres: return gmres(a, m, b, x, c);
    case Method::tfqmr: return tfqmr(a, m, b, x, c);
    case Method::qmrcgstab: return qmrcgstab(a, m, b, x, c);
  }
  throw std::invalid_argument("unknown solver");
}

}  // namespace gw::krylov
