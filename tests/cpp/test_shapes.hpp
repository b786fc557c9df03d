// Test geometry: a star polygon (2D), an icosphere (3D), a circle polygon, random locations.
#pragma once

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "greenwater/geometry.hpp"

namespace gw::test {

/// Counter-clockwise star with `spikes` tips at radius r_out and notches at r_in, centred at c.
template <class Real>
Patch<2, Real> star_polygon(int spikes, double r_out, double r_in, Vec<2, Real> c = Vec<2, Real>::Zero(),
                            PatchType type = PatchType::solid) {
  std::vector<Vec<2, Real>> p;
  for (int i = 0; i < 2 * spikes; ++i) {
    const double t = M_PI * i / spikes, r = i % 2 ? r_in : r_out;
    p.emplace_back(Real(c[0] + r * std::cos(t)), Real(c[1] + r * std::sin(t)));
  }
  return make_polyline<Real>("star", type, std::move(p), true);
}

/// Counter-clockwise regular polygon of n sides inscribed in the circle of radius r about c.
template <class Real>
Patch<2, Real> circle_polygon(int n, double r, Vec<2, Real> c = Vec<2, Real>::Zero(),
                              PatchType type = PatchType::solid) {
  std::vector<Vec<2, Real>> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.emplace_back(Real(c[0] + r * std::cos(t)), Real(c[1] + r * std::sin(t)));
  }
  return make_polyline<Real>("circle", type, std::move(p), true);
}

/// Icosahedron subdivided `levels` times, vertices on the sphere of radius r about c, outward.
template <class Real>
Patch<3, Real> icosphere(int levels, double r, Vec<3, Real> c = Vec<3, Real>::Zero(),
                         PatchType type = PatchType::solid) {
  using V = Eigen::Vector3d;
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<V> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                      {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (V& x : v) x.normalize();
  std::vector<std::array<Index, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<Index>(v.size() - 1);
    };
    std::vector<std::array<Index, 3>> next;
    for (const auto& t : f) {
      const Index ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  std::vector<Vec<3, Real>> vr;
  for (const V& x : v) vr.push_back((c.template cast<double>() + r * x).template cast<Real>());
  std::vector<Index> idx;
  for (const auto& t : f) idx.insert(idx.end(), t.begin(), t.end());
  return make_triangle_mesh<Real>("icosphere", type, std::move(vr), idx);
}

/// The curved test shape of each dimension: a 24-spike star (2D) or a 2-level icosphere (3D),
/// both about the unit circle / sphere.
template <int Dim, class Real>
Patch<Dim, Real> curved_shape() {
  if constexpr (Dim == 2)
    return star_polygon<Real>(24, 1.0, 0.6);
  else
    return icosphere<Real>(2, 1.0);
}

template <int Dim, class Real>
Vec<Dim, Real> uniform_point(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vec<Dim, Real> x;
  for (int k = 0; k < Dim; ++k) x[k] = Real(u(rng));
  return x;
}

/// A rotation in Dim dimensions: by `angle` about the z axis (2D) or about a fixed oblique axis (3D).
template <int Dim, class Real>
Mat<Dim, Real> rotation(double angle) {
  if constexpr (Dim == 2) {
    return Eigen::Rotation2D<double>(angle).toRotationMatrix().cast<Real>();
  } else {
    return Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix().cast<Real>();
  }
}

/// Tolerance for quantities computed a few floating-point operations from exact values, scale 1.
template <class Real>
double tight_tol() {
  return sizeof(Real) == 4 ? 5e-5 : 1e-12;
}

}  // namespace gw::test
