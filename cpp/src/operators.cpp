// Operators: validation, neighbour search, the OpenMP instantiation and the backend factory.
#include "greenwater/operators.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "greenwater/cuda_backend.hpp"
#include "greenwater/operators_impl.hpp"

namespace gw {

namespace {
constexpr std::array<const char*, static_cast<std::size_t>(LaplacianVariant::count)> laplacian_names = {
    "naive", "sum", "basic_inverse", "full_inverse", "sph"};
}

const char* laplacian_name(LaplacianVariant v) {
  const auto k = static_cast<std::size_t>(v);
  if (k >= laplacian_names.size()) throw std::invalid_argument("unknown Laplacian variant");
  return laplacian_names[k];
}

LaplacianVariant parse_laplacian(const std::string& name) {
  for (std::size_t k = 0; k < laplacian_names.size(); ++k)
    if (name == laplacian_names[k]) return static_cast<LaplacianVariant>(k);
  throw std::invalid_argument("unknown Laplacian variant '" + name +
                              "'; choose one of: naive, sum, basic_inverse, full_inverse, sph");
}

LaplacianWeighting default_weighting(LaplacianVariant v) {
  switch (v) {
    case LaplacianVariant::naive: return {Weighting::blunt, Weighting::wendland_c2};           // (5.5) + (5.3)
    case LaplacianVariant::sum: return {Weighting::spiked, Weighting::spiked};                // (5.6) only
    case LaplacianVariant::basic_inverse: return {Weighting::spiked, Weighting::wendland_c2}; // (5.6) + (5.3)
    case LaplacianVariant::full_inverse: return {Weighting::spiked, Weighting::wendland_c2};  // as basic
    case LaplacianVariant::sph: return {Weighting::wendland_c2, Weighting::wendland_c2};      // (5.3)
    default: break;
  }
  throw std::invalid_argument("unknown Laplacian variant");
}

template <int Dim, class Real>
Operators<Dim, Real>::Operators(std::vector<VecT> positions, Real radius, Weighting weighting)
    : positions_(std::move(positions)), radius_(radius), weighting_(weighting) {
  if (!(radius > Real(0)) || !std::isfinite(double(radius)))
    throw std::invalid_argument("radius must be positive and finite (got " + std::to_string(double(radius)) + ")");
  for (std::size_t i = 0; i < positions_.size(); ++i)
    if (!positions_[i].allFinite())
      throw std::invalid_argument("point " + std::to_string(i) + " has a non-finite coordinate (NaN or inf)");
  weighting_name(weighting);  // validates the id
  neighbours_ = find_neighbours<Dim, Real>(Span<const VecT>{positions_.data(), size()}, radius_);
}

template <int Dim, class Real>
double Operators<Dim, Real>::time_laplacian(LaplacianVariant v, LaplacianWeighting w, const Real* f, int repeats) {
  std::vector<Real> out(static_cast<std::size_t>(size()));
  std::vector<double> t;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    clear_cache();
    const auto start = std::chrono::steady_clock::now();
    laplacian(v, w, {f, size(), 1}, {out.data(), size(), 1}, nullptr);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

std::vector<std::string> compiled_backends() {
#ifdef GREENWATER_HAVE_CUDA
  return {"openmp", "cuda"};
#else
  return {"openmp"};
#endif
}

std::vector<std::string> available_backends() {
  std::vector<std::string> b{"openmp"};
#ifdef GREENWATER_HAVE_CUDA
  if (cuda::device_count() > 0) b.push_back("cuda");
#endif
  return b;
}

template <int Dim, class Real>
std::unique_ptr<Operators<Dim, Real>> make_operators(std::vector<Vec<Dim, Real>> positions, Real radius,
                                                     Weighting weighting, const std::string& backend) {
  if (backend == "openmp")
    return std::make_unique<BackendOperators<backend::OpenMP, Dim, Real>>(std::move(positions), radius, weighting,
                                                                          "openmp");
  if (backend == "cuda") {
#ifdef GREENWATER_HAVE_CUDA
    if (cuda::device_count() == 0)
      throw std::invalid_argument("backend 'cuda' is built but no CUDA device is usable here: " +
                                  cuda::device_description() + "; use backend='openmp'");
    return cuda::make_operators<Dim, Real>(std::move(positions), radius, weighting);
#else
    throw std::invalid_argument(
        "backend 'cuda' is not in this build (CUDA toolkit not found at build time); use backend='openmp' or "
        "rebuild with -DGREENWATER_ENABLE_CUDA=ON");
#endif
  }
  throw std::invalid_argument("unknown backend '" + backend + "'; choose 'openmp' or 'cuda'");
}

#define GW_INSTANTIATE(D, R)                                                                                  \
  template class Operators<D, R>;                                                                             \
  template class BackendOperators<backend::OpenMP, D, R>;                                                     \
  template std::unique_ptr<Operators<D, R>> make_operators<D, R>(std::vector<Vec<D, R>>, R, Weighting,        \
                                                                 const std::string&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
