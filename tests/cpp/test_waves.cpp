// Wave theories (wave_field.hpp): the dispersion relation, Laplace's equation and irrotationality,
// the free-surface conditions to the theory's order (residuals falling as a^2 for Airy and a^3 for
// Stokes second order), Wheeler's stretching, and the spectra's moments.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "greenwater/waves/wave_field.hpp"

namespace gw::waves {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double g = standard_gravity;

/// div u and the curl's largest component by central differences.
void div_curl(const WaveField& f, const Vec3d& x, double t, double& div, double& curl) {
  const double h = 1e-5;
  Vec3d du[3];
  for (int a = 0; a < 3; ++a) {
    Vec3d e = Vec3d::Zero();
    e[a] = h;
    du[a] = (f.velocity(x + e, t) - f.velocity(x - e, t)) / (2 * h);  // du / dx_a
  }
  div = du[0][0] + du[1][1] + du[2][2];
  curl = std::max({std::abs(du[1][2] - du[2][1]), std::abs(du[2][0] - du[0][2]), std::abs(du[0][1] - du[1][0])});
}

/// Largest residuals over one wavelength of the kinematic (eta_t + u eta_x - w) and dynamic
/// (p / rho = 0) conditions at z = eta, for a wave along x.
void surface_residuals(const WaveField& f, double wavelength, double& kinematic, double& dynamic) {
  kinematic = dynamic = 0;
  const double h = 1e-6, t = 0.3;
  for (int i = 0; i < 64; ++i) {
    const Vec3d x0(wavelength * i / 64, 0, 0);
    const double eta = f.elevation(x0, t);
    const double eta_t = (f.elevation(x0, t + h) - f.elevation(x0, t - h)) / (2 * h);
    const double eta_x = (f.elevation(x0 + Vec3d(h, 0, 0), t) - f.elevation(x0 - Vec3d(h, 0, 0), t)) / (2 * h);
    const Vec3d xs(x0[0], 0, eta);
    const Vec3d u = f.velocity(xs, t);
    kinematic = std::max(kinematic, std::abs(eta_t + u[0] * eta_x - u[2]));
    dynamic = std::max(dynamic, std::abs(f.dynamic_pressure(xs, t) - g * eta));
  }
}

}  // namespace

TEST(Waves, DispersionRelation) {
  for (double d : {0.3, 2.0, 50.0, 1e4})
    for (double T : {0.8, 2.0, 10.0}) {
      const double w = 2 * pi / T, k = wavenumber(w, d);
      EXPECT_NEAR(g * k * std::tanh(k * d), w * w, 1e-12 * w * w) << "d=" << d << " T=" << T;
    }
  EXPECT_NEAR(wavenumber(2.0, 1e4), 4.0 / g, 1e-12);                    // deep water: k = w^2 / g
  EXPECT_NEAR(wavenumber(0.01, 1.0), 0.01 / std::sqrt(g), 1e-6 * 0.01);  // shallow: k = w / sqrt(g d)
  // thesis table 5.5 #9: lambda = 3.75 m; in 1.5 m of water that is a period of 1.56 s
  const double k9 = 2 * pi / 3.75, T9 = 2 * pi / std::sqrt(g * k9 * std::tanh(k9 * 1.5));
  EXPECT_NEAR(T9, 1.56, 0.005);
  EXPECT_NEAR(Airy(0.2196, T9, 1.5).wavelength(), 3.75, 1e-9);
}

TEST(Waves, AiryKinematics) {
  const Airy f(0.1, 1.6, 1.2, 0.4, 0.7, Stretching::none);
  for (double z : {-1.1, -0.6, -0.2, 0.0}) {
    double div, curl;
    div_curl(f, Vec3d(0.37, -0.2, z), 0.9, div, curl);
    EXPECT_NEAR(div, 0.0, 1e-6) << z;  // Laplace (2.32)
    EXPECT_NEAR(curl, 0.0, 1e-6) << z;
  }
  EXPECT_NEAR(f.velocity(Vec3d(0.3, 0.1, -1.2), 0.4)[2], 0.0, 1e-12);  // the floor (2.33)
  // the local acceleration is the velocity's time derivative
  for (double t : {0.0, 0.31, 1.1}) {
    const Vec3d x(0.2, 0.5, -0.3);
    const Vec3d fd = (f.velocity(x, t + 1e-6) - f.velocity(x, t - 1e-6)) / 2e-6;
    EXPECT_LT((f.acceleration(x, t) - fd).norm(), 1e-6);
  }
  // the linearised surface conditions (2.38), (2.39) at z = 0: eta_t = w, -phi_t = g eta
  const double h = 1e-6;
  for (double t : {0.1, 0.5}) {
    const Vec3d x(0.8, 0.0, 0.0);
    const double eta_t = (f.elevation(x, t + h) - f.elevation(x, t - h)) / (2 * h);
    EXPECT_NEAR(eta_t, f.velocity(x, t)[2], 1e-8);
    EXPECT_NEAR(f.dynamic_pressure(x, t), g * f.elevation(x, t), 1e-10);
  }
}

TEST(Waves, LocalAccelerationIsTheVelocitysTimeDerivative) {
  const auto sea = sea_state(Spectrum::jonswap, 0.1, 1.8, 1.5, 40, 3);
  const Airy airy(0.1, 1.6, 1.5, 0.3);
  const Stokes2 stokes(0.1, 1.6, 1.5, 0.3, 0.0, Stretching::wheeler);
  const Irregular irregular(sea, 1.5);
  for (const WaveField* f : {static_cast<const WaveField*>(&airy), static_cast<const WaveField*>(&stokes),
                             static_cast<const WaveField*>(&irregular)})
    for (double z : {-1.4, -0.3, 0.03})
      for (double t : {0.0, 0.37, 1.3}) {
        const Vec3d x(0.4, 0.2, z);
        const Vec3d fd = (f->velocity(x, t + 1e-6) - f->velocity(x, t - 1e-6)) / 2e-6;
        EXPECT_LT((f->acceleration(x, t) - fd).norm(), 1e-6 * (1 + fd.norm())) << z << " " << t;
      }
}

TEST(Waves, WheelerStretchingGivesZeroPressureAtTheSurface) {
  const Airy f(0.2, 2.0, 1.0);  // Wheeler by default
  for (int i = 0; i < 16; ++i) {
    const Vec3d x0(0.3 * i, 0, 0);
    const double eta = f.elevation(x0, 0.4);
    EXPECT_NEAR(f.dynamic_pressure(Vec3d(x0[0], 0, eta), 0.4) - g * eta, 0.0, 1e-12);
    // at the floor the stretching changes nothing
    EXPECT_NEAR(f.velocity(Vec3d(x0[0], 0, -1.0), 0.4)[0],
                Airy(0.2, 2.0, 1.0, 0, 0, Stretching::none).velocity(Vec3d(x0[0], 0, -1.0), 0.4)[0], 1e-12);
  }
}

TEST(Waves, FreeSurfaceConditionsHoldToEachTheorysOrder) {
  // residuals of the full nonlinear conditions: Airy's fall as a^2, Stokes 2's as a^3
  const double T = 1.6, d = 1.5;
  double airy_k[2], airy_d[2], stokes_k[2], stokes_d[2];
  for (int i = 0; i < 2; ++i) {
    const double H = 0.08 / (1 << i);
    const Airy a(H, T, d, 0, 0, Stretching::none);
    const Stokes2 s(H, T, d, 0, 0, Stretching::none);
    surface_residuals(a, a.wavelength(), airy_k[i], airy_d[i]);
    surface_residuals(s, s.wavelength(), stokes_k[i], stokes_d[i]);
  }
  EXPECT_NEAR(std::log2(airy_k[0] / airy_k[1]), 2.0, 0.3);
  EXPECT_NEAR(std::log2(airy_d[0] / airy_d[1]), 2.0, 0.3);
  EXPECT_GT(std::log2(stokes_k[0] / stokes_k[1]), 2.7);
  EXPECT_GT(std::log2(stokes_d[0] / stokes_d[1]), 2.7);
  EXPECT_LT(stokes_k[0], 0.3 * airy_k[0]);
  EXPECT_LT(stokes_d[0], 0.3 * airy_d[0]);
  // Stokes 2: crest above the trough's depth, the same crest-to-trough height, still irrotational
  const Stokes2 s(0.15, T, d);
  const double crest = s.elevation(Vec3d::Zero(), 0), trough = s.elevation(Vec3d(s.wavelength() / 2, 0, 0), 0);
  EXPECT_GT(crest, -trough);
  EXPECT_NEAR(crest - trough, 0.15, 1e-12);
  double div, curl;
  div_curl(Stokes2(0.15, T, d, 0.3, 0, Stretching::none), Vec3d(0.2, 0.1, -0.4), 0.2, div, curl);
  EXPECT_NEAR(div, 0.0, 1e-6);
  EXPECT_NEAR(curl, 0.0, 1e-6);
}

TEST(Waves, SpectraHaveTheirMoments) {
  // m0 = hs^2 / 16; mean periods T1 = 2 pi m0 / m1 and Tz = 2 pi sqrt(m0 / m2) against the fits
  // of DNV-RP-C205 (3.5.5): T1 / Tp = 0.7303 + 0.04936 g - 0.006556 g^2 + 0.000361 g^3,
  // Tz / Tp = 0.6673 + 0.05037 g - 0.006230 g^2 + 0.0003341 g^3.
  const double hs = 2.5, tp = 9.0;
  for (auto [spectrum, gamma] : {std::pair{Spectrum::jonswap, 3.3}, std::pair{Spectrum::jonswap, 1.0},
                                 std::pair{Spectrum::pierson_moskowitz, 1.0}}) {
    double m0 = 0, m1 = 0, m2 = 0;
    const double dw = 1e-4;
    std::vector<double> omega;
    for (double w = dw / 2; w < 20; w += dw) omega.push_back(w);
    const std::vector<double> density = spectral_density(spectrum, omega, hs, tp, gamma);
    for (std::size_t i = 0; i < omega.size(); ++i) {
      const double w = omega[i], s = density[i] * dw;
      m0 += s;
      m1 += w * s;
      m2 += w * w * s;
    }
    EXPECT_NEAR(4 * std::sqrt(m0), hs, 1e-3 * hs);
    const double t1 = 0.7303 + 0.04936 * gamma - 0.006556 * gamma * gamma + 0.000361 * gamma * gamma * gamma;
    const double tz = 0.6673 + 0.05037 * gamma - 0.006230 * gamma * gamma + 0.0003341 * gamma * gamma * gamma;
    EXPECT_NEAR(2 * pi * m0 / m1 / tp, t1, 0.01) << gamma;
    EXPECT_NEAR(2 * pi * std::sqrt(m0 / m2) / tp, tz, 0.01) << gamma;
  }
}

TEST(Waves, IrregularSeaHasTheSpectrumsVariance) {
  const double hs = 0.1, tp = 1.8, d = 1.5;
  const auto c = sea_state(Spectrum::jonswap, hs, tp, d, 200, 42);
  double m0 = 0;
  for (const auto& w : c) m0 += 0.5 * w.amplitude * w.amplitude;
  EXPECT_NEAR(4 * std::sqrt(m0), hs, 0.01 * hs);  // [0.5, 3] wp holds all but ~0.5 % of m0
  // the sampled elevation's variance over many periods is m0 (deterministic amplitudes)
  const Irregular sea(c, d);
  double v = 0;
  const int n = 200000;
  const double span = 2 * pi / (c[1].omega - c[0].omega);  // the record's repeat period
  for (int i = 0; i < n; ++i) {
    const double e = sea.elevation(Vec3d(0.5, 0, 0), span * i / n);
    v += e * e / n;
  }
  EXPECT_NEAR(v, m0, 0.01 * m0);
  // same seed, same sea; another seed, other phases
  EXPECT_EQ(sea_state(Spectrum::jonswap, hs, tp, d, 200, 42)[17].phase, c[17].phase);
  EXPECT_NE(sea_state(Spectrum::jonswap, hs, tp, d, 200, 43)[17].phase, c[17].phase);
  // one component is an Airy wave
  const WaveComponent w{0.05, 2 * pi / 1.6, wavenumber(2 * pi / 1.6, d), 0.3, 0.2};
  const Irregular one({w}, d);
  const Airy airy(0.1, 1.6, d, 0.2, 0.3);
  const Vec3d x(0.7, 0.4, -0.2);
  EXPECT_NEAR(one.elevation(x, 0.9), airy.elevation(x, 0.9), 1e-14);
  EXPECT_LT((one.velocity(x, 0.9) - airy.velocity(x, 0.9)).norm(), 1e-13);
  EXPECT_LT((one.acceleration(x, 0.9) - airy.acceleration(x, 0.9)).norm(), 1e-12);
  EXPECT_NEAR(one.dynamic_pressure(x, 0.9), airy.dynamic_pressure(x, 0.9), 1e-12);
}

TEST(Waves, RejectsBadInput) {
  EXPECT_THROW(Airy(-0.1, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Airy(0.1, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Stokes2(0.1, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(sea_state(Spectrum::jonswap, 0.1, 1.0, 1.0, 0, 1), std::invalid_argument);
  EXPECT_THROW(spectral_density(Spectrum::jonswap, 1.0, 0.1, 1.0, 0.5), std::invalid_argument);
}

TEST(Waves, StreamFunctionWaveOfOneTermIsAiry) {
  // B_1 = a c / tanh(kd), E = (0, a): the stream function's series is Airy's kinematics (without
  // stretching) below the trough; the pressure is Bernoulli's, Airy's to first order in a
  const double T = 1.6, d = 1.5;
  for (const double H : {0.2, 2e-4}) {
    const Airy airy(H, T, d, 0.3, 0.4, Stretching::none);
    const double k = airy.wavenumber(), c = airy.phase_speed(), a = H / 2;
    const StreamFunctionWave sf(k, c, d, {a * c / std::tanh(k * d)}, {0.0, a}, g * d + 0.5 * c * c, 0.3, 0.4);
    EXPECT_NEAR(sf.wavelength(), airy.wavelength(), 1e-12);
    for (const Vec3d& x : {Vec3d(0.3, 0.1, -0.2), Vec3d(-1.1, 0.7, -1.4), Vec3d(2.0, -0.5, -0.6)}) {
      EXPECT_NEAR(sf.elevation(x, 0.7), airy.elevation(x, 0.7), 1e-14);
      EXPECT_LT((sf.velocity(x, 0.7) - airy.velocity(x, 0.7)).norm(), 1e-12 * (1 + H));
      EXPECT_LT((sf.acceleration(x, 0.7) - airy.acceleration(x, 0.7)).norm(), 1e-11 * (1 + H));
      if (H < 1e-3) EXPECT_NEAR(sf.dynamic_pressure(x, 0.7), airy.dynamic_pressure(x, 0.7), 1e-3 * g * a);
    }
    double div, curl;
    div_curl(sf, Vec3d(0.2, 0.1, -0.4), 0.2, div, curl);
    EXPECT_NEAR(div, 0.0, 1e-6);
    EXPECT_NEAR(curl, 0.0, 1e-6);
  }
  EXPECT_THROW(StreamFunctionWave(1.0, 1.0, 1.0, {}, {0.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(StreamFunctionWave(-1.0, 1.0, 1.0, {0.1}, {0.0, 0.1}, 0.0), std::invalid_argument);
}

TEST(Waves, LatticeFieldIsExactForMultilinearData) {
  // f = 1 + 2 t + 3 x - y + 0.5 z on uneven nodes: the multilinear blend reproduces it inside the
  // lattice, and outside it gives the nearest node's value
  const std::vector<double> t{0.0, 0.4, 1.0}, x{-1.0, 0.5, 2.0, 2.2}, y{0.0, 1.0}, z{-2.0, -0.5, 0.0};
  auto f = [](double tt, double xx, double yy, double zz) { return 1 + 2 * tt + 3 * xx - yy + 0.5 * zz; };
  std::vector<double> eta, u, p;
  for (double tt : t)
    for (double yy : y)
      for (double xx : x) {
        eta.push_back(f(tt, xx, yy, 0.0));
        for (double zz : z) {
          for (int a = 0; a < 3; ++a) u.push_back((a + 1) * f(tt, xx, yy, zz));
          p.push_back(-f(tt, xx, yy, zz));
        }
      }
  const LatticeField field(t, x, y, z, eta, u, p);
  for (const Vec3d& q : {Vec3d(0.1, 0.3, -1.1), Vec3d(2.1, 0.9, -0.2), Vec3d(-0.7, 0.5, -1.9)}) {
    const double tt = 0.77;
    EXPECT_NEAR(field.elevation(q, tt), f(tt, q[0], q[1], 0.0), 1e-12);
    EXPECT_NEAR(field.velocity(q, tt)[2], 3 * f(tt, q[0], q[1], q[2]), 1e-12);
    EXPECT_NEAR(field.dynamic_pressure(q, tt), -f(tt, q[0], q[1], q[2]), 1e-12);
  }
  EXPECT_NEAR(field.velocity(Vec3d(5.0, 0.5, 1.0), 3.0)[0], f(1.0, 2.2, 0.5, 0.0), 1e-12);  // clamped
  EXPECT_NEAR(field.time_scale(), 0.4, 1e-15);
  EXPECT_THROW(LatticeField(t, x, y, z, eta, std::vector<double>(3), p), std::invalid_argument);
  EXPECT_THROW(LatticeField({0.0, 0.0}, x, y, z, eta, u, p), std::invalid_argument);
}

}  // namespace gw::waves

namespace gw::waves {

TEST(Waves, SumAddsAndRampGrowsFromRest) {
  auto airy = std::make_shared<Airy>(0.2, 1.6, 1.0);
  auto current = std::make_shared<UniformCurrent>(Vec3d(0.1, 0.0, -0.02));
  const Sum sum({airy, current});
  const Vec3d x(0.3, 0.0, -0.4);
  EXPECT_NEAR((sum.velocity(x, 0.7) - airy->velocity(x, 0.7) - Vec3d(0.1, 0.0, -0.02)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(sum.elevation(x, 0.7), airy->elevation(x, 0.7));
  EXPECT_DOUBLE_EQ(sum.time_scale(), 1.6);
  EXPECT_THROW(Sum({airy, nullptr}), std::invalid_argument);
  const Ramp ramp(airy, 3.2);
  EXPECT_DOUBLE_EQ(ramp.factor(-1.0), 0.0);
  EXPECT_NEAR(ramp.factor(1.6), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(ramp.factor(4.0), 1.0);
  // the acceleration is d/dt of the ramped velocity: against a central difference
  const double t = 1.1, e = 1e-5;
  const Vec3d fd = (ramp.velocity(x, t + e) - ramp.velocity(x, t - e)) / (2 * e);
  EXPECT_NEAR((ramp.acceleration(x, t) - fd).norm(), 0.0, 1e-8);
  EXPECT_THROW(Ramp(airy, -1.0), std::invalid_argument);
}

}  // namespace gw::waves
