// Run-time access to the weighting functions of weighting.hpp (names, values, normalisation).
#include "greenwater/weighting.hpp"

#include <array>
#include <cmath>

namespace gw {

namespace {
constexpr std::array<const char*, static_cast<std::size_t>(Weighting::count)> names = {
    "linear", "quadratic", "spiky", "lucy", "liu", "wendland_c2", "poly6", "wendland_c4", "blunt", "spiked"};
}

const char* weighting_name(Weighting id) {
  const auto k = static_cast<std::size_t>(id);
  if (k >= names.size()) throw std::invalid_argument("unknown weighting function id");
  return names[k];
}

Weighting parse_weighting(const std::string& name) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (name == names[k]) return static_cast<Weighting>(k);
  std::string valid;
  for (const char* n : names) valid += std::string(valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown weighting function '" + name + "'; choose one of: " + valid);
}

double weight(Weighting id, double q) {
  if (q < 0.0 || q >= 1.0) return 0.0;
  return visit_weighting(id, [q](auto k) { return decltype(k)::w(q); });
}

double weight_derivative(Weighting id, double q) {
  if (q < 0.0 || q >= 1.0) return 0.0;
  return visit_weighting(id, [q](auto k) { return decltype(k)::dw(q); });
}

double normalisation(Weighting id, int dim) {
  if (dim < 1 || dim > 3) throw std::invalid_argument("normalisation: dim must be 1, 2 or 3");
  // integral over the unit d-ball = S_d int_0^1 W(q) q^(d-1) dq, by composite Gauss-Legendre
  // (5 points on each of 200 panels: exact to round-off for these piecewise polynomials,
  // and to ~1e-9 for the q^0.4 of the spiked function).
  static const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
  static const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  const int panels = 200;
  double integral = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double a = double(p) / panels, b = double(p + 1) / panels;
    for (int g = 0; g < 5; ++g) {
      const double q = 0.5 * (a + b) + 0.5 * (b - a) * xg[g];
      integral += 0.5 * (b - a) * wg[g] * weight(id, q) * std::pow(q, dim - 1);
    }
  }
  const double pi = 3.14159265358979323846;
  const double surface = dim == 1 ? 2.0 : dim == 2 ? 2.0 * pi : 4.0 * pi;
  return 1.0 / (surface * integral);
}

}  // namespace gw
