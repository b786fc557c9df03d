// The solver's state as bytes and back: everything the next step reads, so that a run continued
// from a checkpoint repeats the uninterrupted run bit for bit (same thread count). The settings,
// patches and walls are not stored: the restart builds the solver from the same case, and
// load_state refuses bytes of another dimension, precision or format.
//
// Format: the magic "GWSTATE1", Dim and sizeof(Real) as int32, then named records, each the
// name's length and characters, the element size and count (uint64) and the raw elements.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "greenwater/solver/fluid_solver.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

namespace {

constexpr char magic[8] = {'G', 'W', 'S', 'T', 'A', 'T', 'E', '1'};

class StateWriter {
 public:
  template <class T>
  void raw(const T& v) {
    static_assert(std::is_standard_layout<T>::value, "plain data only (Eigen fixed-size vectors included)");
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void array(const char* name, const T* data, std::size_t count) {
    static_assert(std::is_standard_layout<T>::value, "plain data only (Eigen fixed-size vectors included)");
    const std::uint64_t len = std::strlen(name), size = sizeof(T), n = count;
    raw(len);
    out.append(name, len);
    raw(size);
    raw(n);
    out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
  }
  template <class T>
  void vector(const char* name, const std::vector<T>& v) {
    array(name, v.data(), v.size());
  }
  template <class T>
  void scalar(const char* name, const T& v) {
    array(name, &v, 1);
  }
  std::string out;
};

class StateReader {
 public:
  explicit StateReader(const std::string& bytes) : in(bytes) {}
  template <class T>
  T raw() {
    T v;
    need(sizeof(T), "a header");
    std::memcpy(&v, in.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  /// The next record, which must be `name` with elements of T; returns their count and data.
  template <class T>
  std::pair<std::size_t, const char*> record(const char* name) {
    const auto len = raw<std::uint64_t>();
    need(len, name);
    const std::string got(in.data() + pos, len);
    pos += len;
    if (got != name) throw error("expected the record '" + std::string(name) + "', found '" + got + "'");
    const auto size = raw<std::uint64_t>(), n = raw<std::uint64_t>();
    if (size != sizeof(T)) throw error("record '" + got + "' has elements of " + std::to_string(size) + " bytes");
    need(size * n, name);
    const char* data = in.data() + pos;
    pos += size * n;
    return {n, data};
  }
  template <class T>
  void vector(const char* name, std::vector<T>& v) {
    const auto r = record<T>(name);
    v.resize(r.first);
    if (r.first) std::memcpy(static_cast<void*>(v.data()), r.second, r.first * sizeof(T));
  }
  template <class T>
  void scalar(const char* name, T& v) {
    const auto r = record<T>(name);
    if (r.first != 1) throw error("record '" + std::string(name) + "' is not one value");
    std::memcpy(&v, r.second, sizeof(T));
  }
  void finish() const {
    if (pos != in.size()) throw error(std::to_string(in.size() - pos) + " bytes after the last record");
  }
  static std::invalid_argument error(const std::string& what) {
    return std::invalid_argument("solver state: " + what);
  }

 private:
  void need(std::size_t n, const std::string& what) const {
    if (n > in.size() - pos) throw error("truncated in " + what);
  }
  const std::string& in;
  std::size_t pos = 0;
};

/// The records, in order, for both directions (A is StateWriter or StateReader).
template <class A, class Cloud, class Solver>
void records(A& a, Cloud& c, Solver& s) {
  a.vector("position", c.position);
  a.vector("velocity", c.velocity);
  a.vector("acceleration", c.acceleration);
  a.vector("acceleration_previous", c.acceleration_previous);
  a.vector("pressure", c.pressure);
  a.vector("kind", c.kind);
  a.vector("patch", c.patch);
  a.vector("normal", c.normal);
  a.vector("parent", c.parent);
  s(a);
}

}  // namespace

template <int Dim, class Real, class B>
std::string FluidSolver<Dim, Real, B>::save_state() const {
  StateWriter w;
  w.out.append(magic, sizeof(magic));
  w.raw(std::int32_t(Dim));
  w.raw(std::int32_t(sizeof(Real)));
  auto members = [this](StateWriter& a) {
    a.scalar("fluid_size", n_fluid_);
    a.vector("velocity_previous", velocity_previous_);
    a.vector("free_surface", free_surface_);
    a.vector("free_surface_normal", free_surface_normal_);
    a.vector("density", density_);
    a.scalar("time", time_);
    a.scalar("dt_previous", dt_previous_);
    a.scalar("steps", steps_);
    a.scalar("removed_total", removed_total_);
    a.scalar("phase_times", phase_times_);
  };
  records(w, cloud_, members);
  return std::move(w.out);
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::load_state(const std::string& bytes) {
  StateReader r(bytes);
  if (bytes.size() < sizeof(magic) || std::memcmp(bytes.data(), magic, sizeof(magic)) != 0)
    throw StateReader::error("not a greenwater solver state (or another format version)");
  for (std::size_t k = 0; k < sizeof(magic); ++k) r.raw<char>();
  const auto dim = r.raw<std::int32_t>(), real = r.raw<std::int32_t>();
  if (dim != Dim || real != static_cast<std::int32_t>(sizeof(Real)))
    throw StateReader::error("written by a " + std::to_string(dim) + "D solver in " + (real == 4 ? "single" : "double") +
                             " precision; this one is " + std::to_string(Dim) + "D in " +
                             (sizeof(Real) == 4 ? "single" : "double") + " precision");
  // read into a copy, so that a failed load leaves this solver as it was
  PointCloud<Dim, Real> cloud;
  Index n_fluid = 0, steps = 0, removed = 0;
  std::vector<VecT> velocity_previous, free_surface_normal;
  std::vector<std::uint8_t> free_surface;
  std::vector<Real> density;
  double time = 0, dt_previous = 0;
  std::array<double, static_cast<int>(Phase::count)> phase_times{};
  auto members = [&](StateReader& a) {
    a.scalar("fluid_size", n_fluid);
    a.vector("velocity_previous", velocity_previous);
    a.vector("free_surface", free_surface);
    a.vector("free_surface_normal", free_surface_normal);
    a.vector("density", density);
    a.scalar("time", time);
    a.scalar("dt_previous", dt_previous);
    a.scalar("steps", steps);
    a.scalar("removed_total", removed);
    a.scalar("phase_times", phase_times);
  };
  records(r, cloud, members);
  r.finish();
  const std::size_t n = cloud.position.size(), nf = static_cast<std::size_t>(n_fluid);
  for (std::size_t m : {cloud.velocity.size(), cloud.acceleration.size(), cloud.acceleration_previous.size(),
                        cloud.pressure.size(), cloud.kind.size(), cloud.patch.size(), cloud.normal.size(),
                        cloud.parent.size()})
    if (m != n) throw StateReader::error("the point arrays differ in length");
  if (n_fluid < 0 || nf > n || velocity_previous.size() != nf || density.size() != nf)
    throw StateReader::error("the fluid arrays do not match the fluid size");
  cloud_ = std::move(cloud);
  n_fluid_ = n_fluid;
  velocity_previous_ = std::move(velocity_previous);
  free_surface_ = std::move(free_surface);
  free_surface_normal_ = std::move(free_surface_normal);
  density_ = std::move(density);
  time_ = time;
  dt_previous_ = dt_previous;
  steps_ = steps;
  removed_total_ = removed;
  phase_times_ = phase_times;
}

#define GW_INSTANTIATE(D, R)                                                          \
  template std::string FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::save_state() const; \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::load_state(const std::string&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
