// Weighting (smoothing) functions W(q), q = r / h, compactly supported on q < 1.
//
// Thesis appendix C, table C.1 (functions 1-8), the blunt function (5.5) and the spiked
// function (5.6). The absolute scale is irrelevant for the WLS operators because weights
// are Shepard-normalised (3.1)-(3.3); each function is written with W(0) = 1 except where
// the table's form differs, and `normalisation` gives the factor that makes the integral
// over the d-ball of radius h equal one (needed only by the SPH Laplacian baseline).
//
// Each function is a type with static `w(q)` and `dw(q)` (dW/dq), so that kernels are
// instantiated per function and no run-time switch enters a neighbour loop (STYLE.md, 6).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "greenwater/config.hpp"

namespace gw {

enum class Weighting : int {
  linear = 0,   // C.1 #1  1 - q
  quadratic,    // C.1 #2  q^2 - 2q + 1
  spiky,        // C.1 #3  (1 - q)^3                 (Desbrun)
  lucy,         // C.1 #4  (1 - q)^3 (3q + 1)
  liu,          // C.1 #5  -1/4 (1 - q)^2 (15q^2 - 8q - 4)
  wendland_c2,  // C.1 #6  (1 - q)^4 (4q + 1)          also (5.3)
  poly6,        // C.1 #7  (1 - q^2)^4
  wendland_c4,  // C.1 #8  (1 - q)^6 (35/3 q^2 + 6q + 1)
  blunt,        // (5.5)   1 - q^8
  spiked,       // (5.6)   1 - q^0.4
  count
};

/// q^0.4 for q in [0, 1], about twice as fast as pow: y^5 = q^2 solved by Newton's method from
/// a first guess read off the exponent bits (4 steps in double, 3 in float: the result is
/// within 1e-15 resp. 3e-7 of pow). Used by the spiked function (5.6), the sum Laplacian's.
template <class R>
GW_HOST_DEVICE inline R pow_two_fifths(R q) {
  if (!(q > R(1e-30))) return q > R(0) ? R(pow(q, R(0.4))) : R(0);
  R y;
  if constexpr (sizeof(R) == 8) {
    std::uint64_t b;
    memcpy(&b, &q, 8);
    const std::int64_t one = 0x3ff0000000000000ll;
    const std::uint64_t g = static_cast<std::uint64_t>(one + static_cast<std::int64_t>(0.4 * double(std::int64_t(b) - one)));
    memcpy(&y, &g, 8);
  } else {
    std::uint32_t b;
    memcpy(&b, &q, 4);
    const std::int32_t one = 0x3f800000;
    const std::uint32_t g = static_cast<std::uint32_t>(one + static_cast<std::int32_t>(0.4f * float(std::int32_t(b) - one)));
    memcpy(&y, &g, 4);
  }
  const R a = q * q;
  for (int k = 0; k < (sizeof(R) == 8 ? 4 : 3); ++k) {
    const R y2 = y * y;
    y = R(0.8) * y + R(0.2) * a / (y2 * y2);
  }
  return y;
}

namespace weighting {

struct Linear {
  template <class R> GW_HOST_DEVICE static R w(R q) { return R(1) - q; }
  template <class R> GW_HOST_DEVICE static R dw(R) { return R(-1); }
};
struct Quadratic {
  template <class R> GW_HOST_DEVICE static R w(R q) { return q * q - R(2) * q + R(1); }
  template <class R> GW_HOST_DEVICE static R dw(R q) { return R(2) * q - R(2); }
};
struct Spiky {
  template <class R> GW_HOST_DEVICE static R w(R q) { const R a = R(1) - q; return a * a * a; }
  template <class R> GW_HOST_DEVICE static R dw(R q) { const R a = R(1) - q; return R(-3) * a * a; }
};
struct Lucy {
  template <class R> GW_HOST_DEVICE static R w(R q) { const R a = R(1) - q; return a * a * a * (R(3) * q + R(1)); }
  // d/dq [(1-q)^3 (3q+1)] = -12 q (1-q)^2
  template <class R> GW_HOST_DEVICE static R dw(R q) { const R a = R(1) - q; return R(-12) * q * a * a; }
};
struct Liu {
  template <class R> GW_HOST_DEVICE static R w(R q) {
    const R a = R(1) - q;
    return R(-0.25) * a * a * (R(15) * q * q - R(8) * q - R(4));
  }
  // d/dq = -1/4 [ -2(1-q)(15q^2-8q-4) + (1-q)^2 (30q-8) ]
  template <class R> GW_HOST_DEVICE static R dw(R q) {
    const R a = R(1) - q;
    return R(-0.25) * (R(-2) * a * (R(15) * q * q - R(8) * q - R(4)) + a * a * (R(30) * q - R(8)));
  }
};
struct WendlandC2 {
  template <class R> GW_HOST_DEVICE static R w(R q) { const R a = R(1) - q; const R a2 = a * a; return a2 * a2 * (R(4) * q + R(1)); }
  // d/dq [(1-q)^4 (4q+1)] = -20 q (1-q)^3
  template <class R> GW_HOST_DEVICE static R dw(R q) { const R a = R(1) - q; return R(-20) * q * a * a * a; }
};
struct Poly6 {
  template <class R> GW_HOST_DEVICE static R w(R q) { const R a = R(1) - q * q; const R a2 = a * a; return a2 * a2; }
  template <class R> GW_HOST_DEVICE static R dw(R q) { const R a = R(1) - q * q; return R(-8) * q * a * a * a; }
};
struct WendlandC4 {
  template <class R> GW_HOST_DEVICE static R w(R q) {
    const R a = R(1) - q; const R a2 = a * a;
    return a2 * a2 * a2 * (R(35.0 / 3.0) * q * q + R(6) * q + R(1));
  }
  // d/dq = -(56/3) q (1-q)^5 (5q + 1)
  template <class R> GW_HOST_DEVICE static R dw(R q) {
    const R a = R(1) - q; const R a2 = a * a;
    return R(-56.0 / 3.0) * q * a2 * a2 * a * (R(5) * q + R(1));
  }
};
struct Blunt {  // (5.5)
  template <class R> GW_HOST_DEVICE static R w(R q) { const R q2 = q * q; const R q4 = q2 * q2; return R(1) - q4 * q4; }
  template <class R> GW_HOST_DEVICE static R dw(R q) { const R q2 = q * q; const R q4 = q2 * q2; return R(-8) * q4 * q2 * q; }
};
struct Spiked {  // (5.6)
  template <class R> GW_HOST_DEVICE static R w(R q) { return R(1) - pow_two_fifths(q); }
  // dW/dq = -0.4 q^-0.6: unbounded at q -> 0; only the SPH baseline uses dw, never with this function.
  template <class R> GW_HOST_DEVICE static R dw(R q) { return q > R(0) ? R(-0.4) * pow(q, R(-0.6)) : R(0); }
};

}  // namespace weighting

/// Calls f(WeightingType{}) for the run-time id; the only place a weighting id becomes a type.
template <class F>
decltype(auto) visit_weighting(Weighting id, F&& f) {
  switch (id) {
    case Weighting::linear: return f(weighting::Linear{});
    case Weighting::quadratic: return f(weighting::Quadratic{});
    case Weighting::spiky: return f(weighting::Spiky{});
    case Weighting::lucy: return f(weighting::Lucy{});
    case Weighting::liu: return f(weighting::Liu{});
    case Weighting::wendland_c2: return f(weighting::WendlandC2{});
    case Weighting::poly6: return f(weighting::Poly6{});
    case Weighting::wendland_c4: return f(weighting::WendlandC4{});
    case Weighting::blunt: return f(weighting::Blunt{});
    case Weighting::spiked: return f(weighting::Spiked{});
    default: break;
  }
  throw std::invalid_argument("unknown weighting function id " + std::to_string(static_cast<int>(id)));
}

const char* weighting_name(Weighting id);
/// Parses a name such as "wendland_c2"; throws std::invalid_argument listing the valid names.
Weighting parse_weighting(const std::string& name);

/// W(q) and dW/dq for a run-time id (host only; for tests, plots and set-up, not for hot loops).
double weight(Weighting id, double q);
double weight_derivative(Weighting id, double q);

/// Factor sigma such that  sigma / h^d * W(r/h)  integrates to one over the d-ball of radius h.
double normalisation(Weighting id, int dim);

}  // namespace gw
