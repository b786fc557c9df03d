// The internal wavemaker of Choi & Yoon (thesis appendix I): a horizontal momentum source
// s = -2 beta g xi exp(-beta xi^2) sum_j (D_j / omega_j) sin(omega_j t + eps_j) along the waves'
// direction, xi the distance from the source line along it, beta = 20 / w^2 for a source of width
// w, over the whole water column. It makes waves of height H_j on both sides; the amplitudes D_j
// follow from H_j by appendix I's expression (python/greenwater/waves.py: momentum_source_amplitude).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "greenwater/types.hpp"

namespace gw {

template <int Dim>
struct MomentumSource {
  std::string name;
  Vec<Dim, double> centre = Vec<Dim, double>::Zero();     // a point on the source line (plane in 3D)
  Vec<Dim, double> direction = Vec<Dim, double>::Zero();  // horizontal unit vector the waves travel along
  double width = 1;                                       // w: beta = 20 / w^2
  double gravity = 9.81;
  double ramp = 0;                                        // s: the source grows in by a half-cosine
  std::vector<double> amplitude, omega, phase;            // D_j, omega_j, eps_j

  double beta() const { return 20.0 / (width * width); }
  /// s . direction at the signed distance xi from the line and time t (0 beyond |xi| = w).
  double strength(double xi, double t) const {
    if (std::abs(xi) > width) return 0.0;
    double sum = 0;
    for (std::size_t j = 0; j < omega.size(); ++j) sum += amplitude[j] / omega[j] * std::sin(omega[j] * t + phase[j]);
    const double r = ramp > 0 && t < ramp ? 0.5 * (1.0 - std::cos(3.14159265358979323846 * std::max(t, 0.0) / ramp)) : 1.0;
    return -2.0 * beta() * gravity * xi * std::exp(-beta() * xi * xi) * sum * r;
  }
};

}  // namespace gw
