// Weighting functions (appendix C, (5.5), (5.6)): shape, derivative, normalisation.
#include <gtest/gtest.h>

#include <cmath>

#include "greenwater/weighting.hpp"

namespace gw {

TEST(Weighting, NamesRoundTrip) {
  for (int k = 0; k < static_cast<int>(Weighting::count); ++k) {
    const auto w = static_cast<Weighting>(k);
    EXPECT_EQ(parse_weighting(weighting_name(w)), w);
  }
  EXPECT_THROW(parse_weighting("gaussian"), std::invalid_argument);
}

TEST(Weighting, CompactSupportAndMonotone) {
  for (int k = 0; k < static_cast<int>(Weighting::count); ++k) {
    const auto w = static_cast<Weighting>(k);
    EXPECT_NEAR(weight(w, 1.0 - 1e-12), 0.0, 1e-9) << weighting_name(w);
    EXPECT_EQ(weight(w, 1.0), 0.0);
    EXPECT_EQ(weight(w, 1.5), 0.0);
    // Liu's quartic (C.1 #5) dips slightly below zero before its support ends, as published.
    if (w == Weighting::liu) {
      EXPECT_NEAR(weight(w, 0.9), -0.25 * 0.01 * 0.95, 1e-12);
      continue;
    }
    double prev = weight(w, 0.0);
    EXPECT_GT(prev, 0.0) << weighting_name(w);
    for (double q = 0.01; q < 1.0; q += 0.01) {
      const double v = weight(w, q);
      EXPECT_LE(v, prev + 1e-12) << weighting_name(w) << " q=" << q;
      prev = v;
    }
  }
}

TEST(Weighting, DerivativeMatchesFiniteDifference) {
  for (int k = 0; k < static_cast<int>(Weighting::count); ++k) {
    const auto w = static_cast<Weighting>(k);
    for (double q = 0.05; q < 0.95; q += 0.05) {
      const double e = 1e-6;
      const double fd = (weight(w, q + e) - weight(w, q - e)) / (2 * e);
      EXPECT_NEAR(weight_derivative(w, q), fd, 1e-6 * (1 + std::abs(fd))) << weighting_name(w) << " q=" << q;
    }
  }
}

TEST(Weighting, FastTwoFifthsPowerMatchesPow) {
  double worst = 0, worst_f = 0;
  for (int k = 0; k <= 100000; ++k) {
    const double q = k / 100000.0;
    const double e = std::pow(q, 0.4);
    const double ef = std::pow(float(q), 0.4f);
    worst = std::max(worst, std::abs(pow_two_fifths(q) - e) / std::max(e, 1e-300));
    worst_f = std::max(worst_f, std::abs(double(pow_two_fifths(float(q))) - ef) / std::max(ef, 1e-30));
  }
  EXPECT_LT(worst, 4e-15);
  EXPECT_LT(worst_f, 1e-6);
  EXPECT_EQ(pow_two_fifths(0.0), 0.0);
  EXPECT_NEAR(pow_two_fifths(1e-40), std::pow(1e-40, 0.4), 1e-30);
}

TEST(Weighting, NormalisationMatchesClosedForms) {
  const double pi = 3.14159265358979323846;
  // Wendland C2 with support h: 7 / (pi h^2) in 2D, 21 / (2 pi h^3) in 3D.
  EXPECT_NEAR(normalisation(Weighting::wendland_c2, 2), 7.0 / pi, 1e-10);
  EXPECT_NEAR(normalisation(Weighting::wendland_c2, 3), 21.0 / (2.0 * pi), 1e-10);
  // Poly6 as table C.1 gives it, (1 - q^2)^4 (its area 0.406 in table C.2 confirms the power 4).
  EXPECT_NEAR(normalisation(Weighting::poly6, 2), 5.0 / pi, 1e-10);
  EXPECT_NEAR(normalisation(Weighting::poly6, 3), 1.0 / (4.0 * pi * 128.0 / 3465.0), 1e-10);
  // Table C.2 lists the 1-D areas int_0^1 W dq: 1 / (2 * area) in 1D.
  EXPECT_NEAR(normalisation(Weighting::wendland_c2, 1), 1.0 / (2 * 1.0 / 3.0), 1e-10);
  EXPECT_NEAR(normalisation(Weighting::wendland_c4, 1), 1.0 / (2 * 0.296296296296), 1e-9);
  // Spiked (5.6): int_0^1 (1 - q^0.4) q dq = 1/2 - 1/2.4
  EXPECT_NEAR(normalisation(Weighting::spiked, 2), 1.0 / (2 * pi * (0.5 - 1.0 / 2.4)), 1e-6);
}

}  // namespace gw
