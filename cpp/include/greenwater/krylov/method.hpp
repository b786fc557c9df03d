// The Krylov methods the pressure equation can be solved with (thesis §4.2.4, appendix D).
#pragma once

#include <stdexcept>
#include <string>

namespace gw::krylov {

enum class Method { cg, bicgstab, gmres, tfqmr, qmrcgstab };

inline const char* method_name(Method m) {
  switch (m) {
    case Method::cg: return "cg";
    case Method::bicgstab: return "bicgstab";
    case Method::gmres: return "gmres";
    case Method::tfqmr: return "tfqmr";
    case Method::qmrcgstab: return "qmrcgstab";
  }
  return "unknown";
}

inline Method parse_method(const std::string& name) {
  for (Method m : {Method::cg, Method::bicgstab, Method::gmres, Method::tfqmr, Method::qmrcgstab})
    if (name == method_name(m)) return m;
  throw std::invalid_argument("unknown solver '" + name + "'; choose one of: cg, bicgstab, gmres, tfqmr, qmrcgstab");
}

}  // namespace gw::krylov
