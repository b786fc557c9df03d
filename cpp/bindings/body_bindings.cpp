// _core.PrescribedMotion{2,3}, and the conversions of body_bindings.hpp.
#include "body_bindings.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>

namespace gw::bindings {

namespace {

template <int Dim>
Vec<Dim, double> vec_of(const py::handle& h, const char* what) {
  const auto v = h.cast<std::vector<double>>();
  if (static_cast<int>(v.size()) != Dim)
    throw py::value_error(std::string(what) + " must have " + std::to_string(Dim) + " components");
  Vec<Dim, double> out;
  for (int a = 0; a < Dim; ++a) out[a] = v[static_cast<std::size_t>(a)];
  return out;
}

template <int Dim>
Curl<Dim, double> angular_of(const py::handle& h, const char* what) {
  if constexpr (Dim == 2) {
    return h.cast<double>();
  } else {
    return vec_of<3>(h, what);
  }
}

template <int Dim>
std::vector<Vec<Dim, double>> rows_of(const py::array& a, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> arr(a);
  if (arr.ndim() != 2 || arr.shape(1) != Dim)
    throw py::value_error(std::string(what) + " must have shape (N, " + std::to_string(Dim) + ")");
  std::vector<Vec<Dim, double>> out(static_cast<std::size_t>(arr.shape(0)));
  for (py::ssize_t i = 0; i < arr.shape(0); ++i)
    for (int k = 0; k < Dim; ++k) out[static_cast<std::size_t>(i)][k] = arr.at(i, k);
  return out;
}

template <int Dim>
std::vector<Curl<Dim, double>> angular_rows_of(const py::array& a, const char* what) {
  if constexpr (Dim == 2) {
    return py::array_t<double, py::array::c_style | py::array::forcecast>(a).cast<std::vector<double>>();
  } else {
    return rows_of<3>(a, what);
  }
}

template <int Dim>
py::object angular_py(const Curl<Dim, double>& w) {
  if constexpr (Dim == 2) {
    return py::float_(w);
  } else {
    return py::cast(std::vector<double>{w[0], w[1], w[2]});
  }
}

template <int Dim>
py::array_t<double> vec_py(const Vec<Dim, double>& v) {
  py::array_t<double> a(Dim);
  for (int k = 0; k < Dim; ++k) a.mutable_at(k) = v[k];
  return a;
}

template <int Dim>
py::dict motion_dict(const BodyMotion<Dim, double>& m) {
  py::dict d;
  d["centre"] = vec_py<Dim>(m.centre);
  py::array_t<double> R({Dim, Dim});
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) R.mutable_at(a, b) = m.pose.rotation(a, b);
  d["rotation"] = R;
  if constexpr (Dim == 2) {
    d["angle"] = std::atan2(m.pose.rotation(1, 0), m.pose.rotation(0, 0));
  } else {
    const Eigen::Quaterniond q(Eigen::Matrix3d(m.pose.rotation));
    d["quaternion"] = std::vector<double>{q.w(), q.x(), q.y(), q.z()};
  }
  d["velocity"] = vec_py<Dim>(m.velocity);
  d["acceleration"] = vec_py<Dim>(m.acceleration);
  d["angular_velocity"] = angular_py<Dim>(m.angular_velocity);
  d["angular_acceleration"] = angular_py<Dim>(m.angular_acceleration);
  return d;
}

template <int Dim>
void bind_motion(py::module_& m) {
  using PM = PrescribedMotion<Dim>;
  py::class_<PM>(m, ("PrescribedMotion" + std::to_string(Dim)).c_str(),
                 "A body's prescribed motion (appendix J velocity and oscillation, a motion table); "
                 "greenwater/solver/prescribed_motion.hpp")
      .def(py::init([](const py::object& centre) { return PM(vec_of<Dim>(centre, "centre")); }), py::arg("centre"))
      .def("set_velocity_table",
           [](PM& p, const std::vector<double>& t, const py::array& v) { p.set_velocity_table(t, rows_of<Dim>(v, "velocities")); },
           py::arg("times"), py::arg("velocities"))
      .def("set_angular_velocity_table",
           [](PM& p, const std::vector<double>& t, const py::array& w) {
             p.set_angular_velocity_table(t, angular_rows_of<Dim>(w, "angular velocities"));
           },
           py::arg("times"), py::arg("angular_velocities"))
      .def("set_oscillation",
           [](PM& p, const py::object& amplitude, const py::object& rotation, double period, double damping) {
             p.set_oscillation(vec_of<Dim>(amplitude, "amplitude"), angular_of<Dim>(rotation, "rotation"), period, damping);
           },
           py::arg("amplitude"), py::arg("rotation"), py::arg("period"), py::arg("damping") = 0.0)
      .def("set_motion_table",
           [](PM& p, const std::vector<double>& t, const py::array& d, const py::array& angles) {
             p.set_motion_table(t, rows_of<Dim>(d, "displacements"), angular_rows_of<Dim>(angles, "angles"));
           },
           py::arg("times"), py::arg("displacements"), py::arg("angles"))
      .def("__call__", [](const PM& p, double t) { return motion_dict<Dim>(p(t)); }, py::arg("t"),
           "The motion at time t as a dict (centre, rotation, angle/quaternion, velocity, ...)");
}

}  // namespace

template <int Dim>
MotionLaw<Dim> motion_law_of(const py::object& law, const Vec<Dim, double>& centre0) {
  if (py::isinstance<PrescribedMotion<Dim>>(law)) {
    PrescribedMotion<Dim> p = law.cast<PrescribedMotion<Dim>>();
    return [p](double t) { return p(t); };
  }
  if (!PyCallable_Check(law.ptr()))
    throw py::type_error("a body's motion must be a PrescribedMotion" + std::to_string(Dim) + " or a callable t -> dict");
  // the Python object is shared by the std::function's copies; they are made and dropped with the GIL
  auto holder = std::make_shared<py::object>(law);
  return [holder, centre0](double t) {
    py::gil_scoped_acquire gil;
    py::object r = (*holder)(t);
    if (!py::isinstance<py::dict>(r)) throw py::type_error("a body's motion callable must return a dict");
    py::dict d = r.cast<py::dict>();
    BodyMotion<Dim, double> m;
    m.centre = d.contains("centre") ? vec_of<Dim>(d["centre"], "centre") : centre0;
    if (d.contains("rotation")) {
      if constexpr (Dim == 2) {
        const double th = d["rotation"].cast<double>();
        m.pose.rotation << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
      } else {
        m.pose.rotation = d["rotation"].cast<Eigen::Matrix3d>();
      }
    }
    m.pose.translation = m.centre - m.pose.rotation * centre0;
    if (d.contains("velocity")) m.velocity = vec_of<Dim>(d["velocity"], "velocity");
    if (d.contains("acceleration")) m.acceleration = vec_of<Dim>(d["acceleration"], "acceleration");
    if (d.contains("angular_velocity")) m.angular_velocity = angular_of<Dim>(d["angular_velocity"], "angular_velocity");
    if (d.contains("angular_acceleration"))
      m.angular_acceleration = angular_of<Dim>(d["angular_acceleration"], "angular_acceleration");
    return m;
  };
}

template <int Dim>
FreeBodyProperties<Dim> free_body_of(double mass, const py::object& inertia, const py::object& centre,
                                     const std::vector<bool>& free, double added_mass, bool surface_loads) {
  FreeBodyProperties<Dim> p;
  p.surface_loads = surface_loads;
  p.mass = mass;
  if constexpr (Dim == 2) {
    p.inertia = inertia.cast<double>();
  } else {
    p.inertia = inertia.cast<Eigen::Matrix3d>();
  }
  p.centre0 = vec_of<Dim>(centre, "centre");
  constexpr int n = Dim + FreeBodyProperties<Dim>::rotations;
  if (static_cast<int>(free.size()) != n)
    throw py::value_error("free must list " + std::to_string(n) + " degrees of freedom (translations, then rotations)");
  for (int k = 0; k < Dim; ++k) p.translation_free[static_cast<std::size_t>(k)] = free[static_cast<std::size_t>(k)];
  for (int k = 0; k < FreeBodyProperties<Dim>::rotations; ++k)
    p.rotation_free[static_cast<std::size_t>(k)] = free[static_cast<std::size_t>(Dim + k)];
  p.added_mass = added_mass;
  return p;
}

template <int Dim>
Curl<Dim, double> angular_value(const py::object& w, const char* what) {
  return angular_of<Dim>(w, what);
}

template <int Dim>
py::dict body_state_dict(const BodyState<Dim>& s) {
  py::dict d = motion_dict<Dim>(s.motion);
  d["name"] = s.name;
  d["patches"] = s.patches;
  d["force"] = vec_py<Dim>(s.loads.force);
  d["pressure_force"] = vec_py<Dim>(s.loads.pressure_force);
  d["moment"] = angular_py<Dim>(s.loads.moment);
  d["wetted_area"] = s.loads.wetted_area;
  d["surface_force"] = vec_py<Dim>(s.loads.surface_force);
  d["surface_moment"] = angular_py<Dim>(s.loads.surface_moment);
  d["surface_wetted_area"] = s.loads.surface_wetted_area;
  return d;
}

template MotionLaw<2> motion_law_of<2>(const py::object&, const Vec<2, double>&);
template MotionLaw<3> motion_law_of<3>(const py::object&, const Vec<3, double>&);
template FreeBodyProperties<2> free_body_of<2>(double, const py::object&, const py::object&, const std::vector<bool>&,
                                               double, bool);
template FreeBodyProperties<3> free_body_of<3>(double, const py::object&, const py::object&, const std::vector<bool>&,
                                               double, bool);
template Curl<2, double> angular_value<2>(const py::object&, const char*);
template Curl<3, double> angular_value<3>(const py::object&, const char*);
template py::dict body_state_dict<2>(const BodyState<2>&);
template py::dict body_state_dict<3>(const BodyState<3>&);

void bind_bodies(py::module_& m) {
  bind_motion<2>(m);
  bind_motion<3>(m);
}

}  // namespace gw::bindings
