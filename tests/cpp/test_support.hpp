// Shared helpers of the C++ tests: point clouds and the typed-test list.
#pragma once

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "greenwater/types.hpp"

namespace gw::test {

template <int D, class R>
struct Config {
  static constexpr int dim = D;
  using Real = R;
};
using AllConfigs = ::testing::Types<Config<2, float>, Config<2, double>, Config<3, float>, Config<3, double>>;

/// Regular lattice of n^Dim points with spacing dx, optionally scattered by c * dx / 2 (thesis §5.1.1.2).
template <int Dim, class Real>
std::vector<Vec<Dim, Real>> lattice(int n, double dx, double c = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec<Dim, Real>> x;
  int idx[3] = {0, 0, 0};
  const int total = Dim == 2 ? n * n : n * n * n;
  for (int k = 0; k < total; ++k) {
    idx[0] = k % n;
    idx[1] = (k / n) % n;
    idx[2] = k / (n * n);
    Vec<Dim, Real> p;
    for (int a = 0; a < Dim; ++a) p[a] = Real(idx[a] * dx + c * dx / 2 * u(rng));
    x.push_back(p);
  }
  return x;
}

template <int Dim, class Real>
std::vector<Vec<Dim, Real>> random_cloud(int n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, extent);
  std::vector<Vec<Dim, Real>> x(static_cast<std::size_t>(n));
  for (auto& p : x)
    for (int a = 0; a < Dim; ++a) p[a] = Real(u(rng));
  return x;
}

/// Relative round-off tolerance for results that should be exact.
template <class Real>
double exact_tol() {
  return sizeof(Real) == 4 ? 2e-3 : 1e-9;
}

}  // namespace gw::test
