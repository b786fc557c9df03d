// Wave theories of wave_field.hpp: Airy (2.43)-(2.47), Stokes second order, irregular seas from a
// spectrum, with Wheeler's stretching (2.48).
#include "greenwater/waves/wave_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace gw::waves {

namespace {

constexpr double pi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

/// The depth profiles of linear theory without overflow in deep water, at z' (clamped to the floor):
/// cosh(k(z+d)) / sinh(kd), sinh(k(z+d)) / sinh(kd), cosh(k(z+d)) / cosh(kd).
struct Profiles {
  double cs, ss, cc;
};

Profiles profiles(double k, double z, double d) {
  z = std::max(z, -d);
  const double e1 = std::exp(k * z), e2 = std::exp(-k * (z + 2 * d)), e3 = std::exp(-2 * k * d);
  return {(e1 + e2) / (1 - e3), (e1 - e2) / (1 - e3), (e1 + e2) / (1 + e3)};
}

double wheeler(double z, double eta, double d, Stretching s) {
  if (s == Stretching::none) return z;
  return (z - eta) * d / (d + eta);  // (2.48)
}

/// dz'/dt of (2.48) at a fixed point: the profiles move with the surface, -d (d + z) / (d + eta)^2 eta_t.
double wheeler_rate(double z, double eta, double eta_t, double d, Stretching s) {
  if (s == Stretching::none || z <= -d) return 0;
  return -d * (d + z) / ((d + eta) * (d + eta)) * eta_t;
}

void check_regular(double height, double period, double depth) {
  require(height >= 0 && std::isfinite(height), "wave height must be >= 0 m");
  require(period > 0 && std::isfinite(period), "wave period must be > 0 s");
  require(depth > 0 && std::isfinite(depth), "water depth must be > 0 m");
}

}  // namespace

Vec3d WaveField::acceleration(const Vec3d& x, double t) const {
  const double dt = 1e-4 * time_scale();
  return (velocity(x, t + dt) - velocity(x, t - dt)) / (2 * dt);
}

double wavenumber(double omega, double depth, double g) {
  require(omega > 0 && depth > 0 && g > 0, "wavenumber: omega, depth and gravity must be > 0");
  double k = std::max(omega * omega / g, omega / std::sqrt(g * depth));
  for (int it = 0; it < 100; ++it) {
    const double th = std::tanh(k * depth);
    const double f = g * k * th - omega * omega;
    const double df = g * th + g * k * depth * (1 - th * th);
    const double dk = f / df;
    k -= dk;
    if (std::abs(dk) < 1e-15 * k) break;
  }
  return k;
}

// ---- regular waves ----

RegularWave::RegularWave(double height, double period, double depth, double direction, double phase,
                         Stretching stretching, double g)
    : a_(height / 2), period_(period), depth_(depth), theta_(direction), phi_(phase), g_(g), stretching_(stretching) {
  check_regular(height, period, depth);
  omega_ = 2 * pi / period;
  k_ = waves::wavenumber(omega_, depth, g);
}

double RegularWave::wavelength() const { return 2 * pi / k_; }

double RegularWave::phase_at(const Vec3d& x, double t) const {
  return k_ * (x[0] * std::cos(theta_) + x[1] * std::sin(theta_)) - omega_ * t + phi_;
}

double RegularWave::stretched(const Vec3d& x, double t) const {
  return wheeler(x[2], elevation(x, t), depth_, stretching_);
}

// ---- Airy ----

double Airy::elevation(const Vec3d& x, double t) const { return a_ * std::cos(phase_at(x, t)); }

Vec3d Airy::velocity(const Vec3d& x, double t) const {  // (2.46), (2.47)
  const double th = phase_at(x, t);
  const Profiles p = profiles(k_, stretched(x, t), depth_);
  const double uh = a_ * omega_ * p.cs * std::cos(th);
  return {uh * std::cos(theta_), uh * std::sin(theta_), a_ * omega_ * p.ss * std::sin(th)};
}

Vec3d Airy::acceleration(const Vec3d& x, double t) const {  // d/dt of (2.46), (2.47), the stretching's motion included
  const double th = phase_at(x, t), z = stretched(x, t);
  const Profiles p = profiles(k_, z, depth_);
  const double zt = wheeler_rate(x[2], elevation(x, t), a_ * omega_ * std::sin(th), depth_, stretching_);
  const double ah = a_ * omega_ * omega_ * p.cs * std::sin(th) + a_ * omega_ * k_ * p.ss * std::cos(th) * zt;
  return {ah * std::cos(theta_), ah * std::sin(theta_),
          -a_ * omega_ * omega_ * p.ss * std::cos(th) + a_ * omega_ * k_ * p.cs * std::sin(th) * zt};
}

double Airy::dynamic_pressure(const Vec3d& x, double t) const {  // -dphi/dt of (2.44)
  return g_ * a_ * profiles(k_, stretched(x, t), depth_).cc * std::cos(phase_at(x, t));
}

// ---- Stokes second order ----
// phi = A1 cosh(k(z+d)) sin th + A2 cosh(2k(z+d)) sin 2th, A1 = a w / (k sinh kd), A2 = 3/8 a^2 w / sinh^4 kd;
// eta = a cos th + (k a^2 / 4) cosh kd (2 + cosh 2kd) / sinh^3 kd cos 2th;
// p / rho + g z = -phi_t - |u|^2 / 2 + C, C = a^2 w^2 / (4 sinh^2 kd): the phase mean of p at z = eta
// vanishes at second order.

double Stokes2::ursell() const { return 2 * a_ * wavelength() * wavelength() / (depth_ * depth_ * depth_); }

double Stokes2::elevation(const Vec3d& x, double t) const {
  const double th = phase_at(x, t), kd = k_ * depth_, s = std::sinh(kd);
  return a_ * std::cos(th) + 0.25 * k_ * a_ * a_ * std::cosh(kd) * (2 + std::cosh(2 * kd)) / (s * s * s) * std::cos(2 * th);
}

Vec3d Stokes2::velocity(const Vec3d& x, double t) const {
  const double th = phase_at(x, t), z = std::max(stretched(x, t), -depth_), s = std::sinh(k_ * depth_);
  const Profiles p = profiles(k_, z, depth_);
  const double b = 0.75 * a_ * a_ * omega_ * k_ / (s * s * s * s);
  const double uh = a_ * omega_ * p.cs * std::cos(th) + b * std::cosh(2 * k_ * (z + depth_)) * std::cos(2 * th);
  const double w = a_ * omega_ * p.ss * std::sin(th) + b * std::sinh(2 * k_ * (z + depth_)) * std::sin(2 * th);
  return {uh * std::cos(theta_), uh * std::sin(theta_), w};
}

Vec3d Stokes2::acceleration(const Vec3d& x, double t) const {
  const double th = phase_at(x, t), z = std::max(stretched(x, t), -depth_), kd = k_ * depth_, s = std::sinh(kd);
  const Profiles p = profiles(k_, z, depth_);
  const double b = 0.75 * a_ * a_ * omega_ * k_ / (s * s * s * s);
  const double c2 = std::cosh(2 * k_ * (z + depth_)), s2 = std::sinh(2 * k_ * (z + depth_));
  const double eta_t = a_ * omega_ * std::sin(th) +
                       0.5 * omega_ * k_ * a_ * a_ * std::cosh(kd) * (2 + std::cosh(2 * kd)) / (s * s * s) * std::sin(2 * th);
  const double zt = wheeler_rate(x[2], elevation(x, t), eta_t, depth_, stretching_);
  const double ah = a_ * omega_ * omega_ * p.cs * std::sin(th) + 2 * omega_ * b * c2 * std::sin(2 * th) +
                    (a_ * omega_ * k_ * p.ss * std::cos(th) + 2 * k_ * b * s2 * std::cos(2 * th)) * zt;
  const double aw = -a_ * omega_ * omega_ * p.ss * std::cos(th) - 2 * omega_ * b * s2 * std::cos(2 * th) +
                    (a_ * omega_ * k_ * p.cs * std::sin(th) + 2 * k_ * b * c2 * std::sin(2 * th)) * zt;
  return {ah * std::cos(theta_), ah * std::sin(theta_), aw};
}

double Stokes2::dynamic_pressure(const Vec3d& x, double t) const {
  const double th = phase_at(x, t), z = std::max(stretched(x, t), -depth_), s = std::sinh(k_ * depth_);
  const double a2 = 0.375 * a_ * a_ * omega_ / (s * s * s * s);
  const double phi_t = -g_ * a_ * profiles(k_, z, depth_).cc * std::cos(th) -
                       2 * omega_ * a2 * std::cosh(2 * k_ * (z + depth_)) * std::cos(2 * th);
  const Vec3d u = velocity(x, t);
  return -phi_t - 0.5 * u.squaredNorm() + a_ * a_ * omega_ * omega_ / (4 * s * s);
}

// ---- stream-function (Fenton) wave ----

StreamFunctionWave::StreamFunctionWave(double wavenumber, double phase_speed, double depth, std::vector<double> B,
                                       std::vector<double> E, double bernoulli, double direction, double phase,
                                       double gravity)
    : k_(wavenumber), c_(phase_speed), depth_(depth), B_(std::move(B)), E_(std::move(E)), R_(bernoulli),
      theta_(direction), phi_(phase), g_(gravity) {
  if (!(k_ > 0) || !(c_ > 0) || !(depth_ > 0) || !(g_ > 0) || !std::isfinite(k_ * c_ * depth_))
    throw std::invalid_argument("StreamFunctionWave: wavenumber, phase speed, depth and gravity must be positive");
  if (B_.empty() || E_.size() != B_.size() + 1)
    throw std::invalid_argument("StreamFunctionWave: B needs N >= 1 coefficients and E N + 1");
}

double StreamFunctionWave::phase_at(const Vec3d& x, double t) const {
  return k_ * (x[0] * std::cos(theta_) + x[1] * std::sin(theta_)) - k_ * c_ * t + phi_;
}

double StreamFunctionWave::elevation(const Vec3d& x, double t) const {
  const double th = phase_at(x, t);
  double eta = 0;
  for (std::size_t j = 0; j < E_.size(); ++j) eta += E_[j] * std::cos(double(j) * th);
  return eta;
}

namespace {
/// sum_j j B_j {cos, sin}(j th) {cosh, sinh}(j k Z) / cosh(j k d), and the same with j^2: the
/// velocity's and the acceleration's series; the hyperbolic ratios as exponentials (no overflow
/// for deep water: Z <= d + eta).
struct FourierSums {
  double cc = 0, ss = 0, sc2 = 0, cs2 = 0;
};
FourierSums fourier_sums(const std::vector<double>& B, double k, double Z, double d, double th) {
  FourierSums s;
  for (std::size_t i = 0; i < B.size(); ++i) {
    const double j = double(i + 1), a = j * k;
    const double e = std::exp(a * (Z - d)), f = std::exp(-a * (Z + d)), g = 1 + std::exp(-2 * a * d);
    const double ch = (e + f) / g, sh = (e - f) / g;  // cosh(a Z) / cosh(a d), sinh(a Z) / cosh(a d)
    const double c = std::cos(j * th), sn = std::sin(j * th);
    s.cc += j * B[i] * c * ch;
    s.ss += j * B[i] * sn * sh;
    s.sc2 += j * j * B[i] * sn * ch;
    s.cs2 += j * j * B[i] * c * sh;
  }
  return s;
}
}  // namespace

Vec3d StreamFunctionWave::velocity(const Vec3d& x, double t) const {
  const double th = phase_at(x, t);
  const double Z = std::clamp(std::min(x[2], elevation(x, t)) + depth_, 0.0, std::numeric_limits<double>::max());
  const FourierSums s = fourier_sums(B_, k_, Z, depth_, th);
  const double uh = k_ * s.cc, w = k_ * s.ss;
  return {uh * std::cos(theta_), uh * std::sin(theta_), w};
}

Vec3d StreamFunctionWave::acceleration(const Vec3d& x, double t) const {  // d/dt at a fixed point: d(th)/dt = -k c
  const double th = phase_at(x, t);
  const double Z = std::clamp(std::min(x[2], elevation(x, t)) + depth_, 0.0, std::numeric_limits<double>::max());
  const FourierSums s = fourier_sums(B_, k_, Z, depth_, th);
  const double w = k_ * c_;
  const double ah = k_ * w * s.sc2, aw = -k_ * w * s.cs2;
  return {ah * std::cos(theta_), ah * std::sin(theta_), aw};
}

double StreamFunctionWave::dynamic_pressure(const Vec3d& x, double t) const {
  const double th = phase_at(x, t);
  const double Z = std::clamp(std::min(x[2], elevation(x, t)) + depth_, 0.0, std::numeric_limits<double>::max());
  const FourierSums s = fourier_sums(B_, k_, Z, depth_, th);
  const double u = k_ * s.cc - c_, w = k_ * s.ss;
  // p / rho + g z = R - g Z - |u - c|^2 / 2 + g (Z - d)
  return R_ - g_ * depth_ - 0.5 * (u * u + w * w);
}

// ---- a far field on a lattice ----

LatticeField::LatticeField(std::vector<double> t, std::vector<double> x, std::vector<double> y, std::vector<double> z,
                           std::vector<double> eta, std::vector<double> velocity, std::vector<double> pressure)
    : t_(std::move(t)), x_(std::move(x)), y_(std::move(y)), z_(std::move(z)), eta_(std::move(eta)),
      u_(std::move(velocity)), p_(std::move(pressure)) {
  auto increasing = [](const std::vector<double>& v, const char* name) {
    if (v.empty()) throw std::invalid_argument(std::string("LatticeField: ") + name + " needs at least one node");
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]) || (i > 0 && !(v[i] > v[i - 1])))
        throw std::invalid_argument(std::string("LatticeField: the ") + name + " nodes must be finite and increasing");
  };
  increasing(t_, "time");
  increasing(x_, "x");
  increasing(y_, "y");
  increasing(z_, "z");
  const std::size_t nodes = t_.size() * y_.size() * x_.size();
  if (eta_.size() != nodes)
    throw std::invalid_argument("LatticeField: the elevation needs nt * ny * nx = " + std::to_string(nodes) + " values, got " +
                                std::to_string(eta_.size()));
  if (u_.size() != 3 * nodes * z_.size())
    throw std::invalid_argument("LatticeField: the velocity needs nt * ny * nx * nz * 3 = " +
                                std::to_string(3 * nodes * z_.size()) + " values, got " + std::to_string(u_.size()));
  if (!p_.empty() && p_.size() != nodes * z_.size())
    throw std::invalid_argument("LatticeField: the dynamic pressure needs nt * ny * nx * nz = " +
                                std::to_string(nodes * z_.size()) + " values, got " + std::to_string(p_.size()));
  time_scale_ = 1.0;
  for (std::size_t i = 1; i < t_.size(); ++i) time_scale_ = std::min(time_scale_, t_[i] - t_[i - 1]);
}

LatticeField::Bracket LatticeField::bracket(const std::vector<double>& nodes, double v) {
  if (nodes.size() == 1 || v <= nodes.front()) return {0, 0.0};
  if (v >= nodes.back()) return {nodes.size() - 2, 1.0};
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), v) - nodes.begin()) - 1;
  return {i, (v - nodes[i]) / (nodes[i + 1] - nodes[i])};
}

/// The multilinear blend around (x, t): add(weight, it, iy, ix, iz) for each of the (up to) 16
/// lattice nodes with a non-zero weight (without z, the elevation's 8).
template <class F>
void LatticeField::blend(const Vec3d& x, double t, bool with_z, F&& add) const {
  const Bracket b[4] = {bracket(t_, t), bracket(y_, x[1]), bracket(x_, x[0]),
                        with_z ? bracket(z_, x[2]) : Bracket{0, 0.0}};
  for (int corner = 0; corner < 16; ++corner) {
    double w = 1;
    std::size_t i[4];
    for (int k = 0; k < 4; ++k) {
      const int up = (corner >> k) & 1;
      w *= up ? b[k].w : 1 - b[k].w;
      i[k] = b[k].i + std::size_t(up);
    }
    if (w != 0) add(w, i[0], i[1], i[2], i[3]);
  }
}

double LatticeField::elevation(const Vec3d& x, double t) const {
  const std::size_t ny = y_.size(), nx = x_.size();
  double eta = 0;
  blend(x, t, false, [&](double w, std::size_t it, std::size_t iy, std::size_t ix, std::size_t) {
    eta += w * eta_[(it * ny + iy) * nx + ix];
  });
  return eta;
}

Vec3d LatticeField::velocity(const Vec3d& x, double t) const {
  const std::size_t ny = y_.size(), nx = x_.size(), nz = z_.size();
  Vec3d u = Vec3d::Zero();
  blend(x, t, true, [&](double w, std::size_t it, std::size_t iy, std::size_t ix, std::size_t iz) {
    const double* v = &u_[(((it * ny + iy) * nx + ix) * nz + iz) * 3];
    u += w * Vec3d(v[0], v[1], v[2]);
  });
  return u;
}

double LatticeField::dynamic_pressure(const Vec3d& x, double t) const {
  if (p_.empty()) return 0;
  const std::size_t ny = y_.size(), nx = x_.size(), nz = z_.size();
  double p = 0;
  blend(x, t, true, [&](double w, std::size_t it, std::size_t iy, std::size_t ix, std::size_t iz) {
    p += w * p_[((it * ny + iy) * nx + ix) * nz + iz];
  });
  return p;
}

// ---- spectra and irregular seas ----

namespace {

double unscaled_spectrum(Spectrum spectrum, double omega, double wp, double gamma) {
  if (omega <= 0) return 0;
  const double r = wp / omega;
  double s = std::pow(r, 5) * std::exp(-1.25 * r * r * r * r);
  if (spectrum == Spectrum::jonswap) {
    const double sigma = omega <= wp ? 0.07 : 0.09;
    const double q = (omega - wp) / (sigma * wp);
    s *= std::pow(gamma, std::exp(-0.5 * q * q));
  }
  return s;
}

/// m0 of the unscaled spectrum by Simpson's rule over (0.2, 12) wp (the rest is below 1e-7 of m0).
double unscaled_m0(Spectrum spectrum, double wp, double gamma) {
  const int n = 8000;
  const double lo = 0.2 * wp, hi = 12 * wp, h = (hi - lo) / n;
  double sum = unscaled_spectrum(spectrum, lo, wp, gamma) + unscaled_spectrum(spectrum, hi, wp, gamma);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * unscaled_spectrum(spectrum, lo + i * h, wp, gamma);
  return sum * h / 3;
}

/// k (x cos theta + y sin theta) - omega t + phi of one component.
double component_phase(const WaveComponent& w, const Vec3d& x, double t) {
  return w.wavenumber * (x[0] * std::cos(w.direction) + x[1] * std::sin(w.direction)) - w.omega * t + w.phase;
}

void check_sea(double hs, double tp, double gamma) {
  require(hs >= 0 && std::isfinite(hs), "significant wave height must be >= 0 m");
  require(tp > 0 && std::isfinite(tp), "peak period must be > 0 s");
  require(gamma >= 1 && gamma <= 20, "JONSWAP peak enhancement gamma must be in [1, 20]");
}

}  // namespace

double spectral_density(Spectrum spectrum, double omega, double hs, double tp, double gamma) {
  return spectral_density(spectrum, std::vector<double>{omega}, hs, tp, gamma)[0];
}

std::vector<double> spectral_density(Spectrum spectrum, const std::vector<double>& omega, double hs, double tp,
                                     double gamma) {
  check_sea(hs, tp, gamma);
  const double wp = 2 * pi / tp, scale = hs * hs / 16 / unscaled_m0(spectrum, wp, gamma);
  std::vector<double> s(omega.size());
  for (std::size_t i = 0; i < omega.size(); ++i) s[i] = scale * unscaled_spectrum(spectrum, omega[i], wp, gamma);
  return s;
}

std::vector<WaveComponent> sea_state(Spectrum spectrum, double hs, double tp, double depth, int n, std::uint64_t seed,
                                     double gamma, double direction, double omega_lo, double omega_hi, double g) {
  check_sea(hs, tp, gamma);
  require(depth > 0, "water depth must be > 0 m");
  require(n >= 1 && n <= 100000, "number of wave components must be in [1, 100000]");
  const double wp = 2 * pi / tp;
  if (omega_lo <= 0) omega_lo = 0.5 * wp;
  if (omega_hi <= 0) omega_hi = 3.0 * wp;
  require(omega_hi > omega_lo, "the frequency range's upper end must lie above its lower end");
  const double scale = hs * hs / 16 / unscaled_m0(spectrum, wp, gamma), dw = (omega_hi - omega_lo) / n;
  std::mt19937_64 rng(seed);  // the engine's sequence is fixed by the standard; the mapping to [0, 2 pi) is ours
  std::vector<WaveComponent> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double w = omega_lo + (i + 0.5) * dw;
    const double u01 = double(rng() >> 11) * (1.0 / 9007199254740992.0);
    c[i] = {std::sqrt(2 * scale * unscaled_spectrum(spectrum, w, wp, gamma) * dw), w, wavenumber(w, depth, g),
            2 * pi * u01, direction};
  }
  return c;
}

Irregular::Irregular(std::vector<WaveComponent> components, double depth, Stretching stretching, double g)
    : c_(std::move(components)), depth_(depth), g_(g), stretching_(stretching) {
  require(depth > 0, "water depth must be > 0 m");
  for (const auto& w : c_)
    require(w.amplitude >= 0 && w.omega > 0 && w.wavenumber > 0, "wave components need amplitude >= 0, omega > 0, k > 0");
}

double Irregular::time_scale() const {
  double wmax = 0;
  for (const auto& w : c_) wmax = std::max(wmax, w.omega);
  return wmax > 0 ? 2 * pi / wmax : 1.0;
}

double Irregular::elevation(const Vec3d& x, double t) const {
  double eta = 0;
  for (const auto& w : c_)
    eta += w.amplitude * std::cos(component_phase(w, x, t));
  return eta;
}

double Irregular::stretched(const Vec3d& x, double t) const { return wheeler(x[2], elevation(x, t), depth_, stretching_); }

Vec3d Irregular::velocity(const Vec3d& x, double t) const {
  const double z = stretched(x, t);
  Vec3d u = Vec3d::Zero();
  for (const auto& w : c_) {
    const double th = component_phase(w, x, t);
    const Profiles p = profiles(w.wavenumber, z, depth_);
    const double uh = w.amplitude * w.omega * p.cs * std::cos(th);
    u += Vec3d(uh * std::cos(w.direction), uh * std::sin(w.direction), w.amplitude * w.omega * p.ss * std::sin(th));
  }
  return u;
}

Vec3d Irregular::acceleration(const Vec3d& x, double t) const {
  const double z = stretched(x, t);
  Vec3d a = Vec3d::Zero(), dudz = Vec3d::Zero();  // du/dt at the stretched z, and du/dz'
  double eta = 0, eta_t = 0;
  for (const auto& w : c_) {
    const double th = component_phase(w, x, t);
    const Profiles p = profiles(w.wavenumber, z, depth_);
    const double ah = w.amplitude * w.omega * w.omega * p.cs * std::sin(th);
    a += Vec3d(ah * std::cos(w.direction), ah * std::sin(w.direction), -w.amplitude * w.omega * w.omega * p.ss * std::cos(th));
    const double gh = w.amplitude * w.omega * w.wavenumber * p.ss * std::cos(th);
    dudz += Vec3d(gh * std::cos(w.direction), gh * std::sin(w.direction),
                  w.amplitude * w.omega * w.wavenumber * p.cs * std::sin(th));
    eta += w.amplitude * std::cos(th);
    eta_t += w.amplitude * w.omega * std::sin(th);
  }
  return a + dudz * wheeler_rate(x[2], eta, eta_t, depth_, stretching_);
}

double Irregular::dynamic_pressure(const Vec3d& x, double t) const {
  const double z = stretched(x, t);
  double p = 0;
  for (const auto& w : c_) {
    const double th = component_phase(w, x, t);
    p += g_ * w.amplitude * profiles(w.wavenumber, z, depth_).cc * std::cos(th);
  }
  return p;
}

// ---- Ramp ----

Ramp::Ramp(std::shared_ptr<const WaveField> field, double duration) : field_(std::move(field)), duration_(duration) {
  require(field_ != nullptr, "waves::Ramp: the field is null");
  require(duration >= 0 && std::isfinite(duration), "waves::Ramp: the duration must be >= 0 s");
}

double Ramp::factor(double t) const {
  if (t >= duration_) return 1.0;
  if (t <= 0) return 0.0;
  return 0.5 * (1.0 - std::cos(pi * t / duration_));
}

Vec3d Ramp::acceleration(const Vec3d& x, double t) const {
  const double r = factor(t);
  const double dr = t > 0 && t < duration_ ? 0.5 * pi / duration_ * std::sin(pi * t / duration_) : 0.0;
  return r * field_->acceleration(x, t) + dr * field_->velocity(x, t);
}

// ---- Sum ----

Sum::Sum(std::vector<std::shared_ptr<const WaveField>> fields) : fields_(std::move(fields)) {
  for (const auto& f : fields_)
    if (!f) throw std::invalid_argument("waves::Sum: a field is null");
}

double Sum::elevation(const Vec3d& x, double t) const {
  double e = 0;
  for (const auto& f : fields_) e += f->elevation(x, t);
  return e;
}

Vec3d Sum::velocity(const Vec3d& x, double t) const {
  Vec3d u = Vec3d::Zero();
  for (const auto& f : fields_) u += f->velocity(x, t);
  return u;
}

Vec3d Sum::acceleration(const Vec3d& x, double t) const {
  Vec3d a = Vec3d::Zero();
  for (const auto& f : fields_) a += f->acceleration(x, t);
  return a;
}

double Sum::dynamic_pressure(const Vec3d& x, double t) const {
  double p = 0;
  for (const auto& f : fields_) p += f->dynamic_pressure(x, t);
  return p;
}

double Sum::time_scale() const {
  double s = 0;
  for (const auto& f : fields_) s = std::max(s, f->time_scale());
  return s > 0 ? s : 1.0;
}

}  // namespace gw::waves
