// Prescribed rigid-body motions of appendix J (patches' `velocity` and `oscillation`) and a
// motion table (time, displacement, angles: the form experiments publish), as one law that gives
// the body's BodyMotion at any time. The parts a case gives add up: displacements add, rotations
// compose (angles add in 2D). All rotations turn about the body's reference point (its centre of
// gravity at t = 0).
//
// * velocity table [[t_k, v_k], ...]: linear in time between rows, the first and last rows held
//   outside them; the displacement is its exact integral from t = 0.
// * angular-velocity table: the same for omega (rad/s); in 3D the orientation is integrated with
//   the exponential map in sub-steps (exact for a fixed axis).
// * oscillation: displacement A e^{-delta t} sin(2 pi t / T), rotation Theta e^{-delta t}
//   sin(2 pi t / T) about the axis (A: the `direction` vector, Theta: |axis| in radians, delta:
//   `damping`, 1/s), with their exact velocities and accelerations.
// * motion table: rows (t_k, d_k, angles_k) interpolated by cubic Hermite splines whose slopes are
//   the central differences of the rows (one-sided at the ends), so velocity is continuous;
//   2D angle: about z; 3D angles: a rotation vector (axis x angle) per row, composed at the
//   interpolated rotation vector (adequate for the small angles of a tank or a ship).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "greenwater/solver/body_motion.hpp"

namespace gw {

template <int Dim>
class PrescribedMotion {
 public:
  using V = Vec<Dim, double>;
  using A = Curl<Dim, double>;  // angular: a scalar in 2D, a 3-vector in 3D

  explicit PrescribedMotion(V centre) : centre_(centre) {}

  /// Appendix J `velocity`: rows (t_k, v_k), times increasing.
  void set_velocity_table(std::vector<double> t, std::vector<V> v) {
    check_table("velocity", t, v.size());
    vt_ = std::move(t);
    vv_ = std::move(v);
  }
  /// Angular velocity rows (t_k, omega_k), rad/s.
  void set_angular_velocity_table(std::vector<double> t, std::vector<A> w) {
    check_table("angular_velocity", t, w.size());
    wt_ = std::move(t);
    wv_ = std::move(w);
    if constexpr (Dim == 3) integrate_orientation_rows();
  }
  /// Appendix J `oscillation`: amplitude vector of the translation, rotation amplitude (radians;
  /// in 3D a vector along the axis), period T > 0, damping delta >= 0 (1/s).
  void set_oscillation(V amplitude, A rotation, double period, double damping) {
    if (!(period > 0) || !std::isfinite(period)) throw std::invalid_argument("oscillation.period must be positive");
    if (!(damping >= 0) || !std::isfinite(damping)) throw std::invalid_argument("oscillation.damping must be >= 0");
    osc_ = true;
    osc_a_ = amplitude;
    osc_r_ = rotation;
    osc_omega_ = 2 * M_PI / period;
    osc_delta_ = damping;
  }
  /// A motion table: rows (t_k, displacement d_k of the reference point, angles_k).
  void set_motion_table(std::vector<double> t, std::vector<V> d, std::vector<A> angles) {
    check_table("motion table", t, d.size());
    if (angles.size() != t.size()) throw std::invalid_argument("motion table: one angle row per time row");
    if (t.size() < 2) throw std::invalid_argument("motion table: at least two rows are needed");
    mt_ = std::move(t);
    md_ = std::move(d);
    ma_ = std::move(angles);
  }

  /// The body's motion at time t.
  BodyMotion<Dim, double> operator()(double t) const {
    V d = V::Zero(), u = V::Zero(), a = V::Zero();
    A th = zero(), w = zero(), al = zero();
    Mat<Dim, double> R = Mat<Dim, double>::Identity();
    if (!vt_.empty()) table_integral(vt_, vv_, t, d, u, a);
    if (!wt_.empty()) {
      A ang = zero();
      table_integral(wt_, wv_, t, ang, w, al);
      if constexpr (Dim == 2) th += ang;
      else R = orientation_from_rows(t) * R;
    }
    if (osc_) {
      const double e = std::exp(-osc_delta_ * t), s = std::sin(osc_omega_ * t), c = std::cos(osc_omega_ * t);
      const double f = e * s;                                              // e^{-dt} sin(wt)
      const double fp = e * (osc_omega_ * c - osc_delta_ * s);             // its first derivative
      const double fpp = e * ((osc_delta_ * osc_delta_ - osc_omega_ * osc_omega_) * s - 2 * osc_delta_ * osc_omega_ * c);
      d += f * osc_a_;
      u += fp * osc_a_;
      a += fpp * osc_a_;
      if constexpr (Dim == 2) {
        th += f * osc_r_;
      } else {
        R = rotation(A(f * osc_r_)) * R;
      }
      w += fp * osc_r_;
      al += fpp * osc_r_;
    }
    if (!mt_.empty()) {
      V dd, du, da;
      A ta, tw, tal;
      hermite(mt_, md_, t, dd, du, da);
      hermite(mt_, ma_, t, ta, tw, tal);
      d += dd;
      u += du;
      a += da;
      if constexpr (Dim == 2) th += ta;
      else R = rotation(ta) * R;
      w += tw;
      al += tal;
    }
    if constexpr (Dim == 2) R = rotation(th);
    BodyMotion<Dim, double> m;
    m.centre = centre_ + d;
    m.pose.rotation = R;
    m.pose.translation = m.centre - R * centre_;  // x = x_COG(t) + R (x0 - x_COG(0))
    m.velocity = u;
    m.acceleration = a;
    m.angular_velocity = w;
    m.angular_acceleration = al;
    return m;
  }

  const V& reference_centre() const { return centre_; }

 private:
  static A zero() { return detail::zero_curl(static_cast<A*>(nullptr)); }

  static void check_table(const char* what, const std::vector<double>& t, std::size_t n) {
    if (t.empty() || t.size() != n) throw std::invalid_argument(std::string(what) + ": one value per time row, at least one row");
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!std::isfinite(t[k])) throw std::invalid_argument(std::string(what) + ": times must be finite");
      if (k && !(t[k] > t[k - 1])) throw std::invalid_argument(std::string(what) + ": times must increase from row to row");
    }
  }

  static Mat<Dim, double> rotation(const A& th) {
    if constexpr (Dim == 2) {
      Mat<2, double> R;
      R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
      return R;
    } else {
      const double angle = th.norm();
      if (angle == 0) return Mat<3, double>::Identity();
      return Mat<3, double>(Eigen::AngleAxisd(angle, th / angle).toRotationMatrix());
    }
  }

  /// A piecewise-linear rate table: its value f(t), rate derivative and integral from 0.
  template <class T>
  static void table_integral(const std::vector<double>& tk, const std::vector<T>& fk, double t, T& integral, T& value,
                             T& slope) {
    // int_0^s f; typed T: an Eigen expression of the two temporaries would outlive them
    auto primitive = [&](double s) -> T { return T(segment_integral(tk, fk, s) - segment_integral(tk, fk, 0.0)); };
    integral += primitive(t);
    std::size_t k;
    double r;
    locate(tk, t, k, r);
    if (tk.size() == 1 || t <= tk.front() || t >= tk.back()) {
      value += t <= tk.front() ? fk.front() : fk.back();
      return;
    }
    value += fk[k] + r * (fk[k + 1] - fk[k]);
    slope += (fk[k + 1] - fk[k]) / (tk[k + 1] - tk[k]);
  }
  /// int_{t_0}^{s} f for the table held constant outside its rows.
  template <class T>
  static T segment_integral(const std::vector<double>& tk, const std::vector<T>& fk, double s) {
    if (s <= tk.front()) return (s - tk.front()) * fk.front();
    T sum = 0.0 * fk.front();
    for (std::size_t k = 0; k + 1 < tk.size(); ++k) {
      if (s <= tk[k]) break;
      const double b = std::min(s, tk[k + 1]), h = b - tk[k];
      const double r = h / (tk[k + 1] - tk[k]);
      sum += h * (fk[k] + 0.5 * r * (fk[k + 1] - fk[k]));
    }
    if (s > tk.back()) sum += (s - tk.back()) * fk.back();
    return sum;
  }
  /// The row interval holding t: t_k <= t < t_{k+1}, r its fraction (clamped at the ends).
  static void locate(const std::vector<double>& tk, double t, std::size_t& k, double& r) {
    k = 0;
    if (tk.size() < 2) {
      r = 0;
      return;
    }
    while (k + 2 < tk.size() && t >= tk[k + 1]) ++k;
    r = std::min(1.0, std::max(0.0, (t - tk[k]) / (tk[k + 1] - tk[k])));
  }
  /// Cubic Hermite interpolation through the rows with central-difference slopes; value, first
  /// and second derivative at t (held at the end rows outside them, zero rates there).
  template <class T>
  static void hermite(const std::vector<double>& tk, const std::vector<T>& fk, double t, T& f, T& fp, T& fpp) {
    const std::size_t n = tk.size();
    if (t <= tk.front() || t >= tk.back()) {
      f = t <= tk.front() ? fk.front() : fk.back();
      fp = 0.0 * fk.front();
      fpp = 0.0 * fk.front();
      return;
    }
    std::size_t k;
    double r;
    locate(tk, t, k, r);
    auto slope = [&](std::size_t j) -> T {
      if (j == 0) return (fk[1] - fk[0]) / (tk[1] - tk[0]);
      if (j == n - 1) return (fk[n - 1] - fk[n - 2]) / (tk[n - 1] - tk[n - 2]);
      return (fk[j + 1] - fk[j - 1]) / (tk[j + 1] - tk[j - 1]);
    };
    const double h = tk[k + 1] - tk[k], s = r;
    const T m0 = slope(k) * h, m1 = slope(k + 1) * h;
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s, h01 = -2 * s * s * s + 3 * s * s,
                 h11 = s * s * s - s * s;
    const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1, d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
    const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
    f = h00 * fk[k] + h10 * m0 + h01 * fk[k + 1] + h11 * m1;
    fp = (d00 * fk[k] + d10 * m0 + d01 * fk[k + 1] + d11 * m1) / h;
    fpp = (e00 * fk[k] + e10 * m0 + e01 * fk[k + 1] + e11 * m1) / (h * h);
  }

  // 3D angular-velocity table: orientations at the row times (and at t = 0), integrated once.
  static constexpr int kSubsteps = 64;
  void integrate_orientation_rows() {
    if constexpr (Dim == 3) {
      rows_q_.clear();
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      // from t = 0 to the first row (the first row's omega held before it), then row to row
      q = advance(q, 0.0, wt_.front());
      rows_q_.push_back(q);
      for (std::size_t k = 0; k + 1 < wt_.size(); ++k) {
        q = advance(q, wt_[k], wt_[k + 1]);
        rows_q_.push_back(q);
      }
    }
  }
  Eigen::Quaterniond advance(Eigen::Quaterniond q, double a, double b) const {
    if constexpr (Dim == 3) {
      const double h = (b - a) / kSubsteps;
      for (int s = 0; s < kSubsteps; ++s) {
        A I = zero(), w = zero(), al = zero();
        table_integral(wt_, wv_, a + (s + 0.5) * h, I, w, al);  // the midpoint's omega
        const double ang = w.norm() * h;
        if (ang > 0) q = Eigen::Quaterniond(Eigen::AngleAxisd(ang, w / w.norm())) * q;
      }
      return q.normalized();
    } else {
      return q;
    }
  }
  Mat<Dim, double> orientation_from_rows(double t) const {
    if constexpr (Dim == 3) {
      if (t <= wt_.front()) return Mat<3, double>(advance(Eigen::Quaterniond::Identity(), 0.0, t).toRotationMatrix());
      std::size_t k = 0;
      while (k + 1 < wt_.size() && t >= wt_[k + 1]) ++k;
      return Mat<3, double>(advance(rows_q_[k], wt_[k], t).toRotationMatrix());
    } else {
      return Mat<Dim, double>::Identity();
    }
  }

  V centre_;
  std::vector<double> vt_, wt_, mt_;
  std::vector<V> vv_, md_;
  std::vector<A> wv_, ma_;
  std::vector<Eigen::Quaterniond> rows_q_;
  bool osc_ = false;
  V osc_a_ = V::Zero();
  A osc_r_ = zero();
  double osc_omega_ = 0, osc_delta_ = 0;
};

}  // namespace gw
