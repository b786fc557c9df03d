// The solver's state as bytes and back: everything the next step reads, so that a run continued
// from a checkpoint repeats the uninterrupted run bit for bit (same thread count). The settings,
// patches and walls are not stored: the restart builds the solver from the same case, and
// load_state refuses bytes of another dimension, precision or format.
//
// Format: the magic "GWSTATE2", Dim and sizeof(Real) as int32, then named records, each the
// name's length and characters, the element size and count (uint64) and the raw elements.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/solver/free_body.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

namespace {

constexpr char magic[8] = {'G', 'W', 'S', 'T', 'A', 'T', 'E', '2'};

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

/// The header: the magic, Dim and sizeof(Real).
template <int Dim, class Real>
void write_header(StateWriter& w) {
  w.out.append(magic, sizeof(magic));
  w.raw(std::int32_t(Dim));
  w.raw(std::int32_t(sizeof(Real)));
}

template <int Dim, class Real>
void read_header(const std::string& bytes, StateReader& r) {
  if (bytes.size() < sizeof(magic) || std::memcmp(bytes.data(), magic, sizeof(magic)) != 0)
    throw StateReader::error("not a greenwater solver state (or another format version)");
  for (std::size_t k = 0; k < sizeof(magic); ++k) r.raw<char>();
  const auto dim = r.raw<std::int32_t>(), real = r.raw<std::int32_t>();
  if (dim != Dim || real != static_cast<std::int32_t>(sizeof(Real)))
    throw StateReader::error("written by a " + std::to_string(dim) + "D solver in " + (real == 4 ? "single" : "double") +
                             " precision; this one is " + std::to_string(Dim) + "D in " +
                             (sizeof(Real) == 4 ? "single" : "double") + " precision");
}

}  // namespace

/// Every record, in order, for both directions (Archive: StateWriter or StateReader).
template <int Dim, class Real, class B>
template <class Archive>
void FluidSolver<Dim, Real, B>::state_records(Archive& a) {
  a.vector("position", cloud_.position);
  a.vector("velocity", cloud_.velocity);
  a.vector("acceleration", cloud_.acceleration);
  a.vector("acceleration_previous", cloud_.acceleration_previous);
  a.vector("pressure", cloud_.pressure);
  a.vector("kind", cloud_.kind);
  a.vector("patch", cloud_.patch);
  a.vector("normal", cloud_.normal);
  a.vector("parent", cloud_.parent);
  a.scalar("fluid_size", n_fluid_);
  a.vector("velocity_previous", velocity_previous_);
  a.vector("free_surface", free_surface_);
  a.vector("free_surface_normal", free_surface_normal_);
  a.vector("density", density_);
  a.scalar("time", time_);
  a.scalar("dt_previous", dt_previous_);
  a.scalar("steps", steps_);
  a.scalar("removed_total", removed_total_);
  // per inlet: its points made, removed and withheld so far, its ledger's flux and next lane,
  // then every lane's candidate offset
  std::vector<double> lanes;
  for (const auto& in : inlets_) {
    lanes.insert(lanes.end(), {double(in.created), double(in.removed), double(in.withheld), in.flux, double(in.next_lane)});
    lanes.insert(lanes.end(), in.behind.begin(), in.behind.end());
  }
  a.vector("inlet_lanes", lanes);
  if constexpr (std::is_same_v<Archive, StateReader>) {
    std::size_t want = 0;
    for (const auto& in : inlets_) want += 5 + in.behind.size();
    if (lanes.size() != want)
      throw StateReader::error("the state's inlets have " + std::to_string(lanes.size()) + " values; this solver's " +
                               std::to_string(want));
    std::size_t k = 0;
    for (auto& in : inlets_) {
      in.created = static_cast<Index>(lanes[k++]);
      in.removed = static_cast<Index>(lanes[k++]);
      in.withheld = static_cast<Index>(lanes[k++]);
      in.flux = lanes[k++];
      in.next_lane = static_cast<std::size_t>(lanes[k++]);
      for (double& b : in.behind) b = lanes[k++];
    }
  }
  // per relaxation zone: the points its elevation relaxation made and removed so far
  std::vector<double> zones;
  for (const auto& z : relaxation_zones_) zones.insert(zones.end(), {double(z.created), double(z.removed)});
  a.vector("relaxation_ledger", zones);
  if constexpr (std::is_same_v<Archive, StateReader>) {
    if (zones.size() != 2 * relaxation_zones_.size())
      throw StateReader::error("the state has " + std::to_string(zones.size() / 2) + " relaxation zones; this solver " +
                               std::to_string(relaxation_zones_.size()));
    for (std::size_t k = 0; k < relaxation_zones_.size(); ++k) {
      relaxation_zones_[k].created = static_cast<Index>(zones[2 * k]);
      relaxation_zones_[k].removed = static_cast<Index>(zones[2 * k + 1]);
    }
  }
  a.scalar("phase_times", phase_times_);
  std::vector<double> free_bodies = free_body_records();  // their motion and last load drive the next step
  a.vector("free_bodies", free_bodies);
  if constexpr (std::is_same_v<Archive, StateReader>) set_free_body_records(free_bodies);
}

namespace {
// centre, rotation, velocity, acceleration, angular velocity and acceleration; force, moment,
// pressure force, wetted area, surface force, moment and wetted area
constexpr int free_body_values(int dim) { return dim == 2 ? 2 + 4 + 2 + 2 + 1 + 1 + 2 + 1 + 2 + 1 + 2 + 1 + 1 : 3 + 9 + 3 + 3 + 3 + 3 + 3 + 3 + 3 + 1 + 3 + 3 + 1; }

template <int Dim>
void motion_values(std::vector<double>& r, const BodyMotion<Dim, double>& m, const BodyLoads<Dim>& l) {
  auto put = [&r](const auto& v) {
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(v)>>) {
      r.push_back(v);
    } else {
      for (Eigen::Index k = 0; k < v.size(); ++k) r.push_back(v.data()[k]);
    }
  };
  put(m.centre), put(m.pose.rotation), put(m.velocity), put(m.acceleration), put(m.angular_velocity),
      put(m.angular_acceleration), put(l.force), put(l.moment), put(l.pressure_force), put(l.wetted_area), put(l.surface_force), put(l.surface_moment),
      put(l.surface_wetted_area);
}

template <int Dim>
const double* values_motion(const double* p, BodyMotion<Dim, double>& m, BodyLoads<Dim>& l) {
  auto get = [&p](auto& v) {
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(v)>>) {
      v = *p++;
    } else {
      for (Eigen::Index k = 0; k < v.size(); ++k) v.data()[k] = *p++;
    }
  };
  get(m.centre), get(m.pose.rotation), get(m.velocity), get(m.acceleration), get(m.angular_velocity),
      get(m.angular_acceleration), get(l.force), get(l.moment), get(l.pressure_force), get(l.wetted_area), get(l.surface_force), get(l.surface_moment),
      get(l.surface_wetted_area);
  return p;
}
}  // namespace

template <int Dim, class Real, class B>
std::vector<double> FluidSolver<Dim, Real, B>::free_body_records() const {
  std::vector<double> r;
  for (const auto& bd : bodies_)
    if (bd.free) motion_values<Dim>(r, bd.now, bd.loads);
  return r;
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::set_free_body_records(const std::vector<double>& r) {
  std::size_t n = 0;
  for (const auto& bd : bodies_) n += bd.free ? 1 : 0;
  if (r.size() != n * static_cast<std::size_t>(free_body_values(Dim)))
    throw StateReader::error("the state holds " + std::to_string(r.size() / free_body_values(Dim)) +
                             " free bodies; this solver has " + std::to_string(n));
  const double* p = r.data();
  for (auto& bd : bodies_)
    if (bd.free) {
      p = values_motion<Dim>(p, bd.now, bd.loads);
      bd.now.pose.translation = bd.now.centre - bd.now.pose.rotation * bd.free->centre0;
      bd.next = bd.now;
    }
}

template <int Dim, class Real, class B>
std::string FluidSolver<Dim, Real, B>::save_state() const {
  StateWriter w;
  write_header<Dim, Real>(w);
  const_cast<FluidSolver*>(this)->state_records(w);  // the writer only reads the members
  return std::move(w.out);
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::load_state(const std::string& bytes) {
  const std::string previous = save_state();  // a failed load puts this back
  try {
    StateReader r(bytes);
    read_header<Dim, Real>(bytes, r);
    state_records(r);
    r.finish();
    const auto& c = cloud_;
    const std::size_t n = c.position.size(), nf = static_cast<std::size_t>(n_fluid_);
    for (std::size_t m : {c.velocity.size(), c.acceleration.size(), c.acceleration_previous.size(), c.pressure.size(),
                          c.kind.size(), c.patch.size(), c.normal.size(), c.parent.size()})
      if (m != n) throw StateReader::error("the point arrays differ in length");
    if (n_fluid_ < 0 || nf > n || velocity_previous_.size() != nf || density_.size() != nf)
      throw StateReader::error("the fluid arrays do not match the fluid size");
    place_bodies(time_);  // prescribed bodies: their placement is their law's at the loaded time
  } catch (...) {
    StateReader r(previous);
    read_header<Dim, Real>(previous, r);
    state_records(r);
    throw;
  }
}

#define GW_INSTANTIATE(D, R)                                                          \
  template std::vector<double> FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::free_body_records() const; \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::set_free_body_records(const std::vector<double>&); \
  template std::string FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::save_state() const; \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::load_state(const std::string&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
