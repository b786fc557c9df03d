// Meshless WLS operators on a fixed point cloud (thesis §3.1-3.3), on a chosen backend.
//
// An Operators object owns a copy of the positions and their neighbour lists within the
// compact radius h (the radius at which every weighting function vanishes, W = 0 for r >= h).
// Stencil quantities (B_i, o_i, omega_i) are computed once per weighting function on first
// use and cached. Fields are passed as host arrays, optionally strided (one component of an
// (N, d) array); the OpenMP backend reads and writes them in place.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "greenwater/kernels/laplacian.hpp"
#include "greenwater/neighbour_search.hpp"
#include "greenwater/types.hpp"
#include "greenwater/weighting.hpp"

namespace gw {

const char* laplacian_name(LaplacianVariant v);
/// Parses "naive" | "sum" | "basic_inverse" | "full_inverse" | "sph"; throws listing the names.
LaplacianVariant parse_laplacian(const std::string& name);

/// The weighting functions the thesis pairs with each Laplacian (§5.1.1.2): the function
/// for the Laplacian's own sums, and the one for the gradient it needs (if any).
struct LaplacianWeighting {
  Weighting laplacian;
  Weighting gradient;
};
LaplacianWeighting default_weighting(LaplacianVariant v);

template <int Dim, class Real>
class Operators {
 public:
  using VecT = Vec<Dim, Real>;
  using MatT = Mat<Dim, Real>;
  using CurlT = Curl<Dim, Real>;

  virtual ~Operators() = default;

  virtual const char* backend() const = 0;
  Index size() const { return static_cast<Index>(positions_.size()); }
  Real radius() const { return radius_; }
  Weighting weighting() const { return weighting_; }
  const std::vector<VecT>& positions() const { return positions_; }
  const NeighbourLists& neighbours() const { return neighbours_; }

  /// B_i (3.9), o_i (3.12), B_i o_i, 1/omega_i (3.2) and StencilFlag per point; any pointer may be null.
  virtual void renormalisation(Weighting w, MatT* b, VecT* o, VecT* bo, Real* inverse_weight_sum,
                               std::uint8_t* quality) = 0;
  /// eq. (3.10) for a scalar field.
  virtual void gradient(Weighting w, StridedSpan<const Real> f, VecT* out) = 0;
  /// eq. (3.10) per component: out[i](a, b) = d u_a / d x_b.
  virtual void jacobian(Weighting w, const VecT* u, MatT* out) = 0;
  /// eq. (3.23).
  virtual void divergence(Weighting w, const VecT* u, Real* out) = 0;
  /// eq. (3.25); the out-of-plane component in 2D.
  virtual void curl(Weighting w, const VecT* u, CurlT* out) = 0;
  /// One of the Laplacians of §3.3.2 or the SPH baseline; quality (may be null) gets StencilFlags.
  virtual void laplacian(LaplacianVariant v, LaplacianWeighting w, StridedSpan<const Real> f, StridedSpan<Real> out,
                         std::uint8_t* quality) = 0;
  /// eq. (3.46).
  virtual void neighbourhood_volume(Weighting w, Real* out) = 0;
  /// Shepard interpolation (3.4) at other locations; NaN and stencil_isolated where no point is within h.
  virtual void interpolate(Weighting w, StridedSpan<const Real> f, Span<const VecT> at, StridedSpan<Real> out,
                           std::uint8_t* quality) = 0;
  /// Drops cached stencils (e.g. to time their computation).
  virtual void clear_cache() = 0;

  /// Median wall time in seconds of one Laplacian evaluation from scratch (stencils and the
  /// gradient it needs included, neighbour search excluded): the analogue of table 5.1.
  double time_laplacian(LaplacianVariant v, LaplacianWeighting w, const Real* f, int repeats);

 protected:
  Operators(std::vector<VecT> positions, Real radius, Weighting weighting);

  std::vector<VecT> positions_;
  Real radius_;
  Weighting weighting_;
  NeighbourLists neighbours_;
};

/// Names of the backends compiled into this build ("openmp", and "cuda" when built with CUDA).
std::vector<std::string> compiled_backends();
/// Backends usable now: compiled ones whose device is present.
std::vector<std::string> available_backends();

/// Builds operators on `backend` ("openmp" or "cuda"); throws std::invalid_argument with the
/// reason for a bad radius, a non-finite coordinate or an unavailable backend.
template <int Dim, class Real>
std::unique_ptr<Operators<Dim, Real>> make_operators(std::vector<Vec<Dim, Real>> positions, Real radius,
                                                     Weighting weighting, const std::string& backend = "openmp");

}  // namespace gw
