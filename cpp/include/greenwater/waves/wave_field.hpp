// The far-field solution a small meshless domain is fed from (thesis §2.6, §3.9): the free-surface
// elevation, velocity, acceleration and dynamic pressure at any point and time. Inlets, relaxation
// zones and the coupling to a potential-flow solver read their targets through this interface.
//
// Conventions (every implementation): SI units; points are (x, y, z) with z up from the still-water
// level (a 2D case passes (x, 0, z), see at_point below); the sea floor is at z = -depth; a regular
// wave travels along (cos theta, sin theta, 0) with phase  k (x cos theta + y sin theta) - omega t + phi,
// so eta = a cos(phase) (the thesis's (2.43) with the phase's sign turned).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace gw::waves {

using Vec3d = Eigen::Vector3d;

constexpr double standard_gravity = 9.80665;

/// How kinematics are evaluated above the still-water level (§2.6.2).
enum class Stretching : int {
  wheeler = 0,  // (2.48): z -> (z - eta) d / (d + eta); zero dynamic pressure at the actual surface
  none,         // the theory's expressions as they are (extrapolated above z = 0)
};

class WaveField {
 public:
  virtual ~WaveField() = default;
  /// Free-surface elevation above the still-water level at the horizontal position of x.
  virtual double elevation(const Vec3d& x, double t) const = 0;
  /// Fluid velocity.
  virtual Vec3d velocity(const Vec3d& x, double t) const = 0;
  /// Local acceleration du/dt at a fixed point (with Wheeler's stretching, its motion included);
  /// the default differences velocity() in time.
  virtual Vec3d acceleration(const Vec3d& x, double t) const;
  /// Dynamic pressure per unit density, p / rho + g z (m^2/s^2): the pressure beyond hydrostatics.
  virtual double dynamic_pressure(const Vec3d& x, double t) const = 0;
  /// Time scale used by the default acceleration's difference (a period, or 1 s).
  virtual double time_scale() const { return 1.0; }
};

/// What a regular wave of any theory has: height, period, depth, direction and phase, the
/// wavenumber of the linear dispersion relation, and the stretching of its kinematics.
class RegularWave : public WaveField {
 public:
  double time_scale() const override { return period_; }
  double wavelength() const;
  double wavenumber() const { return k_; }
  double phase_speed() const { return omega_ / k_; }
  double angular_frequency() const { return omega_; }

 protected:
  RegularWave(double height, double period, double depth, double direction, double phase, Stretching stretching,
              double gravity);
  double phase_at(const Vec3d& x, double t) const;   // k (x cos theta + y sin theta) - omega t + phi
  double stretched(const Vec3d& x, double t) const;  // z' at which the profile functions are evaluated
  double a_, period_, depth_, theta_, phi_, g_, omega_, k_;
  Stretching stretching_;
};

/// Linear (Airy) wave (2.43)-(2.47), finite depth.
class Airy final : public RegularWave {
 public:
  Airy(double height, double period, double depth, double direction = 0, double phase = 0,
       Stretching stretching = Stretching::wheeler, double gravity = standard_gravity)
      : RegularWave(height, period, depth, direction, phase, stretching, gravity) {}
  double elevation(const Vec3d& x, double t) const override;
  Vec3d velocity(const Vec3d& x, double t) const override;
  Vec3d acceleration(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override;
};

/// Stokes second-order wave (Dean & Dalrymple 1991, §11): crest-to-trough height 2a, the linear
/// dispersion relation; a mean return flow is not added (zero mass flux is the user's current).
class Stokes2 final : public RegularWave {
 public:
  Stokes2(double height, double period, double depth, double direction = 0, double phase = 0,
          Stretching stretching = Stretching::wheeler, double gravity = standard_gravity)
      : RegularWave(height, period, depth, direction, phase, stretching, gravity) {}
  double elevation(const Vec3d& x, double t) const override;
  Vec3d velocity(const Vec3d& x, double t) const override;
  Vec3d acceleration(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override;
  /// Ursell number H lambda^2 / d^3: Stokes second order is meant for U < ~26 (Le Mehaute).
  double ursell() const;
};

/// A steady nonlinear regular wave by Fenton's Fourier approximation of the stream function
/// (Rienecker & Fenton 1981; Fenton 1988), any steepness up to breaking. In the frame moving with
/// the crest, X = x - c t from it, Z = z + d from the floor:
///   u = k sum_j j B_j cos(j k X) cosh(j k Z) / cosh(j k d),  w = k sum_j j B_j sin(j k X) sinh(j k Z) / cosh(j k d),
///   eta = sum_j E_j cos(j k X) (E_0 the mean level above the still-water level, 0 for a mean depth d),
///   p / rho = R - g Z - ((u - c)^2 + w^2) / 2 (Bernoulli, steady in the moving frame),
/// with zero mean Eulerian current. The coefficients come from a solver of the collocation
/// equations (python/greenwater/waves.py: Fenton). Above the surface the kinematics are the
/// surface's (the series is evaluated at min(z, eta)).
class StreamFunctionWave final : public WaveField {
 public:
  StreamFunctionWave(double wavenumber, double phase_speed, double depth, std::vector<double> B, std::vector<double> E,
                     double bernoulli, double direction = 0, double phase = 0, double gravity = standard_gravity);
  double elevation(const Vec3d& x, double t) const override;
  Vec3d velocity(const Vec3d& x, double t) const override;
  Vec3d acceleration(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override;
  double time_scale() const override { return 2 * 3.14159265358979323846 / (k_ * c_); }
  double wavelength() const { return 2 * 3.14159265358979323846 / k_; }
  double wavenumber() const { return k_; }
  double phase_speed() const { return c_; }
  double period() const { return time_scale(); }

 private:
  double phase_at(const Vec3d& x, double t) const;  // k X = k (x cos theta + y sin theta) - omega t + phi
  double k_, c_, depth_;
  std::vector<double> B_, E_;  // B_[j-1] = B_j, j = 1..N; E_[j] = E_j, j = 0..N
  double R_, theta_, phi_, g_;
};

/// A uniform current: eta = 0, u = U.
class UniformCurrent final : public WaveField {
 public:
  explicit UniformCurrent(const Vec3d& velocity) : u_(velocity) {}
  double elevation(const Vec3d&, double) const override { return 0; }
  Vec3d velocity(const Vec3d&, double) const override { return u_; }
  Vec3d acceleration(const Vec3d&, double) const override { return Vec3d::Zero(); }
  double dynamic_pressure(const Vec3d&, double) const override { return 0; }

 private:
  Vec3d u_;
};

/// Fields superposed: elevations, velocities, accelerations and dynamic pressures add (a wave on
/// a current, or a wave with the uniform return current that takes its mean mass transport back).
class Sum final : public WaveField {
 public:
  explicit Sum(std::vector<std::shared_ptr<const WaveField>> fields);
  double elevation(const Vec3d& x, double t) const override;
  Vec3d velocity(const Vec3d& x, double t) const override;
  Vec3d acceleration(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override;
  double time_scale() const override;
  const std::vector<std::shared_ptr<const WaveField>>& fields() const { return fields_; }

 private:
  std::vector<std::shared_ptr<const WaveField>> fields_;
};

/// A field grown in from rest over `duration` seconds by the half-cosine r(t) = (1 - cos(pi t /
/// duration)) / 2 (1 after it): a far field switched on at t = 0 would jolt still water.
/// Elevation, velocity and dynamic pressure are r times the field's; the acceleration is
/// r a + r' u.
class Ramp final : public WaveField {
 public:
  Ramp(std::shared_ptr<const WaveField> field, double duration);
  double elevation(const Vec3d& x, double t) const override { return factor(t) * field_->elevation(x, t); }
  Vec3d velocity(const Vec3d& x, double t) const override { return factor(t) * field_->velocity(x, t); }
  Vec3d acceleration(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override { return factor(t) * field_->dynamic_pressure(x, t); }
  double time_scale() const override { return field_->time_scale(); }
  double factor(double t) const;

 private:
  std::shared_ptr<const WaveField> field_;
  double duration_;
};

/// A far field given on a lattice: the elevation at horizontal nodes and times, the velocity and
/// dynamic pressure at horizontal nodes, heights z and times, interpolated linearly in each (a
/// potential-flow solver's output, or a function sampled in Python). Nodes along every axis
/// increasing, not necessarily evenly spaced; outside the lattice the nearest node's values (so a
/// point above the top height gets the top's kinematics). 2D fields have one y node.
class LatticeField final : public WaveField {
 public:
  /// eta: nt * ny * nx values, index (it, iy, ix) -> (it * ny + iy) * nx + ix; velocity: 3 values per
  /// (it, iy, ix, iz) node, index (((it * ny + iy) * nx + ix) * nz + iz) * 3; pressure (per unit
  /// density, m^2/s^2) one per such node, or empty for zero.
  LatticeField(std::vector<double> t, std::vector<double> x, std::vector<double> y, std::vector<double> z,
               std::vector<double> eta, std::vector<double> velocity, std::vector<double> pressure = {});
  double elevation(const Vec3d& x, double t) const override;
  Vec3d velocity(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override;
  double time_scale() const override { return time_scale_; }

 private:
  struct Bracket {  // the nodes i, i + 1 a coordinate lies between, and the weight of i + 1
    std::size_t i;
    double w;
  };
  static Bracket bracket(const std::vector<double>& nodes, double v);
  template <class F>
  void blend(const Vec3d& x, double t, bool with_z, F&& add) const;
  std::vector<double> t_, x_, y_, z_, eta_, u_, p_;
  double time_scale_;
};

/// One linear component of an irregular sea.
struct WaveComponent {
  double amplitude, omega, wavenumber, phase, direction;
};

/// Wave spectra S(omega) in m^2 s (one-sided, angular frequency).
enum class Spectrum : int { jonswap = 0, pierson_moskowitz };

/// JONSWAP (gamma, sigma 0.07 / 0.09) or Pierson-Moskowitz (gamma = 1) with significant height hs and
/// peak period tp, scaled so that m0 = hs^2 / 16 over (0, infinity).
double spectral_density(Spectrum spectrum, double omega, double hs, double tp, double gamma = 3.3);
/// The same at many frequencies (the normalisation integrated once).
std::vector<double> spectral_density(Spectrum spectrum, const std::vector<double>& omega, double hs, double tp,
                                     double gamma = 3.3);

/// Components of a sea state: n frequencies equally spaced over [omega_lo, omega_hi] (defaults
/// 0.5 and 3 times the peak; ~99.7 % of m0 for JONSWAP), amplitudes sqrt(2 S dw) at each frequency
/// (deterministic amplitudes), phases uniform from the seed, all along one direction.
std::vector<WaveComponent> sea_state(Spectrum spectrum, double hs, double tp, double depth, int n, std::uint64_t seed,
                                     double gamma = 3.3, double direction = 0, double omega_lo = 0, double omega_hi = 0,
                                     double gravity = standard_gravity);

/// The linear superposition of components (§2.6.2), stretched by the total elevation.
class Irregular final : public WaveField {
 public:
  Irregular(std::vector<WaveComponent> components, double depth, Stretching stretching = Stretching::wheeler,
            double gravity = standard_gravity);
  double elevation(const Vec3d& x, double t) const override;
  Vec3d velocity(const Vec3d& x, double t) const override;
  Vec3d acceleration(const Vec3d& x, double t) const override;
  double dynamic_pressure(const Vec3d& x, double t) const override;
  double time_scale() const override;
  const std::vector<WaveComponent>& components() const { return c_; }

 private:
  double stretched(const Vec3d& x, double t) const;
  std::vector<WaveComponent> c_;
  double depth_, g_;
  Stretching stretching_;
};

/// k tanh(k d) = omega^2 / g (2.45), by Newton from the deep- or shallow-water guess.
double wavenumber(double omega, double depth, double gravity = standard_gravity);

/// A point of a Dim-dimensional case as the field's (x, y, z): 2D (x, z) is (x, 0, z).
template <int Dim, class V>
Vec3d at_point(const V& p) {
  if constexpr (Dim == 2) return Vec3d(double(p[0]), 0.0, double(p[1]));
  else return Vec3d(double(p[0]), double(p[1]), double(p[2]));
}

}  // namespace gw::waves
