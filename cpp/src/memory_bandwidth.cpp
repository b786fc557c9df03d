// STREAM-like triad; see memory_bandwidth.hpp.
#include "greenwater/memory_bandwidth.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "greenwater/parallel.hpp"

namespace gw {

double stream_triad_bandwidth(std::size_t n, int repeats) {
  const Index m = static_cast<Index>(n);
  std::vector<double> a(n), b(n), c(n);
  parallel_for_streaming(backend::OpenMP{}, m, [&](Index i) {  // first touch by the threads that use the pages
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  });
  std::vector<double> rates;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    double* pa = a.data();
    const double* pb = b.data();
    const double* pc = c.data();
    parallel_for_streaming(backend::OpenMP{}, m, [=](Index i) { pa[i] = pb[i] + 3.0 * pc[i]; });
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(24.0 * double(n) / t);
  }
  std::nth_element(rates.begin(), rates.begin() + rates.size() / 2, rates.end());
  return rates[rates.size() / 2];
}

}  // namespace gw
