// Shared pieces of the Krylov solvers (thesis §4.2.4, appendix D): stopping rule, result,
// preconditioners and the vector kernels they are written with.
//
// Solvers are written against two concepts (STYLE.md, 5):
//   Operator:       Index size() const;  void apply(const Real* x, Real* y) const;   y = A x
//   Preconditioner: void apply(const Real* r, Real* z) const;                         z = M^-1 r
// Dot products accumulate in double in a fixed order (parallel_sum): results reproduce bit
// for bit whatever the thread count.
//
// The backend is a type: an operator that names one (`using backend_type = B;`) has its
// solver's vector kernels launched there; an operator that names none runs on OpenMP.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "greenwater/parallel.hpp"

namespace gw::krylov {

struct Control {
  int max_iterations = 1000;
  double tolerance = 1e-8;  // on the relative residual ||b - A x|| / ||b||
  int restart = 50;         // GMRES(m)
  /// Optional exact solution: the relative error ||x_k - x*|| / ||x*|| is then recorded per
  /// iteration (for the solver-comparison charts of figure 5.14).
  const void* exact = nullptr;
};

/// The backend an operator's vectors live on: Op::backend_type, or OpenMP.
template <class Op, class = void>
struct backend_of {
  using type = backend::OpenMP;
};
template <class Op>
struct backend_of<Op, std::void_t<typename Op::backend_type>> {
  using type = typename Op::backend_type;
};
template <class Op>
using backend_of_t = typename backend_of<Op>::type;

enum class Status { converged, max_iterations, breakdown, not_finite };

inline const char* status_name(Status s) {
  switch (s) {
    case Status::converged: return "converged";
    case Status::max_iterations: return "max_iterations";
    case Status::breakdown: return "breakdown";
    case Status::not_finite: return "not_finite";
  }
  return "unknown";
}

struct Result {
  Status status = Status::max_iterations;
  int iterations = 0;       // iterations done (each with one or two operator applications)
  int applications = 0;     // operator applications
  double residual = 0.0;    // final true relative residual ||b - A x|| / ||b||
  std::vector<double> residual_history;  // relative residual (or the method's bound) per iteration
  std::vector<double> error_history;     // relative error per iteration, when Control::exact is set
  std::string message;
  bool converged() const { return status == Status::converged; }
};

/// No preconditioning.
template <class Real, class B = backend::OpenMP>
struct IdentityPreconditioner {
  using backend_type = B;
  Index n;
  void apply(const Real* r, Real* z) const {
    parallel_for_streaming(B{}, n, [=] GW_HOST_DEVICE(Index i) { z[i] = r[i]; });
  }
};

/// Jacobi (diagonal) preconditioning, the thesis's choice (appendix D): z_i = r_i / A_ii.
template <class Real, class B = backend::OpenMP>
struct JacobiPreconditioner {
  using backend_type = B;
  std::vector<Real> inverse_diagonal;
  template <class Op>
  explicit JacobiPreconditioner(const Op& a) : inverse_diagonal(static_cast<std::size_t>(a.size())) {
    a.diagonal(inverse_diagonal.data());
    for (Real& d : inverse_diagonal) d = d != Real(0) ? Real(1) / d : Real(1);
  }
  void apply(const Real* r, Real* z) const {
    const Real* m = inverse_diagonal.data();
    parallel_for_streaming(B{}, static_cast<Index>(inverse_diagonal.size()), [=] GW_HOST_DEVICE(Index i) { z[i] = m[i] * r[i]; });
  }
};

// ---- vector kernels, on backend B -------------------------------------------------------------------

template <class B = backend::OpenMP, class Real>
double dot(Index n, const Real* a, const Real* b) {
  return parallel_sum<double>(B{}, n, [=] GW_HOST_DEVICE(Index i) { return double(a[i]) * double(b[i]); });
}

template <class B = backend::OpenMP, class Real>
double norm(Index n, const Real* a) {
  return std::sqrt(dot<B>(n, a, a));
}

/// y = a x + b y
template <class B = backend::OpenMP, class Real>
void axpby(Index n, double a, const Real* x, double b, Real* y) {
  const Real ar = Real(a), br = Real(b);
  parallel_for_streaming(B{}, n, [=] GW_HOST_DEVICE(Index i) { y[i] = ar * x[i] + br * y[i]; });
}

/// p = r + beta (p - omega v): the search direction of BiCGStab and QMRCGStab.
template <class B = backend::OpenMP, class Real>
void bicg_direction(Index n, const Real* r, const Real* v, double beta, double omega, Real* p) {
  const Real bt = Real(beta), om = Real(omega);
  parallel_for_streaming(B{}, n, [=] GW_HOST_DEVICE(Index i) { p[i] = r[i] + bt * (p[i] - om * v[i]); });
}

template <class B = backend::OpenMP, class Real>
void copy(Index n, const Real* x, Real* y) {
  parallel_for_streaming(B{}, n, [=] GW_HOST_DEVICE(Index i) { y[i] = x[i]; });
}

/// r = b - A x; returns ||r||.
template <class Op, class Real>
double residual(const Op& a, const Real* b, const Real* x, Real* r) {
  using B = backend_of_t<Op>;
  const Index n = a.size();
  a.apply(x, r);
  parallel_for_streaming(B{}, n, [=] GW_HOST_DEVICE(Index i) { r[i] = b[i] - r[i]; });
  return norm<B>(n, r);
}

/// Book-keeping shared by the solvers: history, the exact-error monitor, the final residual.
template <class Op, class Real>
class Monitor {
  using B = backend_of_t<Op>;

 public:
  Monitor(const Op& a, const Real* b, const Control& c, Result& res)
      : a_(a), b_(b), control_(c), result_(res), n_(a.size()), scratch_(static_cast<std::size_t>(a.size())) {
    bnorm_ = norm<B>(n_, b);
    if (c.exact) {
      exact_ = static_cast<const Real*>(c.exact);
      exact_norm_ = norm<B>(n_, exact_);
      if (exact_norm_ == 0.0) exact_norm_ = 1.0;
    }
  }
  double bnorm() const { return bnorm_; }
  /// Relative value of an absolute residual norm (||b|| = 0: the absolute one).
  double relative(double rnorm) const { return bnorm_ > 0.0 ? rnorm / bnorm_ : rnorm; }
  bool wants_error() const { return exact_ != nullptr; }

  /// Records iteration k's relative residual (and error of x if monitored); false if not finite.
  bool record(double rel_residual, const Real* x) {
    result_.iterations += 1;
    result_.residual_history.push_back(rel_residual);
    if (exact_ && x) {
      const Real* e = exact_;
      const double err = std::sqrt(parallel_sum<double>(B{}, n_, [=] GW_HOST_DEVICE(Index i) {
        const double d = double(x[i]) - double(e[i]);
        return d * d;
      }));
      result_.error_history.push_back(err / exact_norm_);
    }
    return std::isfinite(rel_residual);
  }

  /// The true relative residual of x (one operator application).
  double true_residual(const Real* x) {
    result_.applications += 1;
    return relative(residual(a_, b_, x, scratch_.data()));
  }

  Result& finish(Status s, const Real* x, const std::string& message = "") {
    result_.status = s;
    result_.residual = true_residual(x);
    if (!std::isfinite(result_.residual)) result_.status = Status::not_finite;
    // a breakdown at an iterate that already meets the tolerance is a lucky one: converged
    if (s == Status::breakdown && result_.residual <= control_.tolerance) {
      result_.status = Status::converged;
      result_.message = "converged (" + message + " at the solution)";
      return result_;
    }
    if (result_.status == Status::converged && result_.residual > 10.0 * control_.tolerance) {
      // the recurrence said converged but the true residual disagrees (round-off drift)
      result_.status = Status::max_iterations;
      result_.message = "recurrence residual converged but the true residual is " + std::to_string(result_.residual);
    } else {
      result_.message = message;
    }
    return result_;
  }

 private:
  const Op& a_;
  const Real* b_;
  const Control& control_;
  Result& result_;
  Index n_;
  std::vector<Real> scratch_;
  double bnorm_ = 0.0;
  const Real* exact_ = nullptr;
  double exact_norm_ = 1.0;
};

/// Applies A and counts it.
template <class Op, class Real>
inline void apply_counted(const Op& a, const Real* x, Real* y, Result& r) {
  a.apply(x, y);
  r.applications += 1;
}

/// A tiny quantity, below which a Krylov denominator counts as a breakdown.
inline bool negligible(double v, double scale) { return !(std::abs(v) > 1e-300 + 1e-30 * scale); }

}  // namespace gw::krylov
