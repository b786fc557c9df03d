// Uses greenwater::core from an installed tree: the gradient of a linear field on a lattice.
#include <greenwater/operators.hpp>

#include <cstdio>
#include <vector>

int main() {
  std::vector<gw::Vec<2, double>> x;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) x.emplace_back(0.05 * i, 0.05 * j);
  auto ops = gw::make_operators<2, double>(x, 0.13, gw::Weighting::wendland_c2);
  std::vector<double> f(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) f[i] = 3.0 * x[i][0] - x[i][1];
  std::vector<gw::Vec<2, double>> g(x.size());
  ops->gradient(gw::Weighting::wendland_c2, {f.data(), ops->size(), 1}, g.data());
  double worst = 0.0;
  for (const auto& v : g) worst = std::max(worst, (v - gw::Vec<2, double>(3.0, -1.0)).norm());
  std::printf("greenwater consumer: %d points, max gradient error %.2e\n", ops->size(), worst);
  return worst < 1e-10 ? 0 : 1;
}
