// Sampling the solution for output: pressure at probes, free-surface elevation at wave probes.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "greenwater/neighbour_search.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

template <int Dim, class Real, class B>
std::vector<Real> FluidSolver<Dim, Real, B>::sample_pressure(const std::vector<VecT>& at) const {
  const Index n = cloud_.size();
  std::vector<Real> out(at.size(), Real(0));
  if (at.empty() || n == 0) return out;
  const NeighbourLists nb = find_neighbours_at<Dim, Real>(Span<const VecT>{cloud_.position.data(), n},
                                                          Span<const VecT>{at.data(), static_cast<Index>(at.size())}, h_);
  const Weighting w = default_weighting(LaplacianVariant::sum).gradient;
  // Moving least squares of degree 1 about the probe, exact for linear fields (a probe on a
  // wall or near the floor has a one-sided stencil: the Shepard mean (3.4) is off by the
  // stencil's offset times the gradient, 1 % of rho g h 2 Delta above the floor of the still-water
  // tank at Delta = H/10). Falls back to the Shepard mean where the fit is singular, and is kept
  // within the range of the neighbours' values: with a few points on one side (a jet tip
  // reaching a wall probe) the extrapolated fit gave -24 kPa spikes (Lobovsky 2D, 10 mm).
  using M = Eigen::Matrix<double, Dim + 1, Dim + 1>;
  using Col = Eigen::Matrix<double, Dim + 1, 1>;
  for (std::size_t q = 0; q < at.size(); ++q) {
    M a = M::Zero();
    Col rhs = Col::Zero();
    double sw = 0, sp = 0;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Index k = nb.offsets[q]; k < nb.offsets[q + 1]; ++k) {
      const Index j = nb.indices[k];
      const VecT d = cloud_.position[j] - at[q];
      const double wj = weight(w, double(d.norm() / h_));
      Col e;
      e[0] = 1;
      for (int c = 0; c < Dim; ++c) e[c + 1] = double(d[c] / h_);
      a += wj * e * e.transpose();
      rhs += wj * double(cloud_.pressure[j]) * e;
      sw += wj;
      sp += wj * double(cloud_.pressure[j]);
      if (wj > 0) {
        lo = std::min(lo, double(cloud_.pressure[j]));
        hi = std::max(hi, double(cloud_.pressure[j]));
      }
    }
    if (!(sw > 0)) continue;
    const Eigen::JacobiSVD<M> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    out[q] = sv[Dim] > 1e-6 * sv[0] ? Real(std::clamp(double(svd.solve(rhs)[0]), lo, hi)) : Real(sp / sw);
  }
  return out;
}

template <int Dim, class Real, class B>
std::vector<Real> FluidSolver<Dim, Real, B>::wave_elevation(const std::vector<VecT>& at) const {
  std::vector<Real> out(at.size(), std::numeric_limits<Real>::quiet_NaN());
  for (std::size_t q = 0; q < at.size(); ++q) {
    Real best = -std::numeric_limits<Real>::infinity();
    for (Index i = 0; i < n_fluid_; ++i) {
      const VecT& x = cloud_.position[i];
      Real r2 = 0;
      for (int a = 0; a < Dim - 1; ++a) r2 += (x[a] - at[q][a]) * (x[a] - at[q][a]);
      if (r2 < delta_ * delta_ && x[Dim - 1] > best) best = x[Dim - 1];
    }
    if (std::isfinite(double(best))) out[q] = best + Real(0.5) * delta_;
  }
  return out;
}

#define GW_INSTANTIATE(D, R) template std::vector<R> FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::sample_pressure(const std::vector<Vec<D, R>>&) const; template std::vector<R> FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::wave_elevation(const std::vector<Vec<D, R>>&) const;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
