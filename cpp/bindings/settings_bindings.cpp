// Binding of the flow solver's settings (solver_settings.hpp) as the typed class
// _core.SolverSettings and its enums. A default-constructed SolverSettings carries the numerical
// defaults; the case layer (python/greenwater/settings.py) maps case fields onto its attributes.
// Assigning a value of the wrong type raises TypeError; unknown attributes raise AttributeError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "greenwater/solver/solver_settings.hpp"

namespace py = pybind11;

namespace gw::bindings {

namespace {

/// A d-vector (d <= 3) as the settings' 3-array, the missing components zero.
std::array<double, 3> array3(const std::vector<double>& v, const char* name) {
  if (v.empty() || v.size() > 3)
    throw py::value_error(std::string("SolverSettings.") + name + " takes 1 to 3 components");
  std::array<double, 3> a{0, 0, 0};
  for (std::size_t k = 0; k < v.size(); ++k) a[k] = v[k];
  return a;
}

/// def_readwrite that also records the attribute's name for SolverSettings.fields().
template <class Class, class T>
void field(Class& c, std::vector<std::string>& names, const char* name, T SolverSettings::*member) {
  c.def_readwrite(name, member);
  names.emplace_back(name);
}

}  // namespace

void bind_settings(py::module_& m) {
  py::enum_<VelocityScheme>(m, "VelocityScheme", "Velocity update of table 3.1")
      .value("bdf1", VelocityScheme::bdf1)
      .value("bdf2", VelocityScheme::bdf2)
      .value("bdfa", VelocityScheme::bdfa);
  py::enum_<PbdVelocity>(m, "PbdVelocity", "What the PBD correction (§3.8.3) does to a point's velocity")
      .value("keep", PbdVelocity::keep)
      .value("take_back", PbdVelocity::take_back)
      .value("projection", PbdVelocity::projection);
  py::enum_<krylov::Method>(m, "KrylovMethod", "Krylov method of the pressure solve (§4.2.4)")
      .value("cg", krylov::Method::cg)
      .value("bicgstab", krylov::Method::bicgstab)
      .value("gmres", krylov::Method::gmres)
      .value("tfqmr", krylov::Method::tfqmr)
      .value("qmrcgstab", krylov::Method::qmrcgstab);
  py::enum_<Preconditioner>(m, "Preconditioner", "Preconditioner of the pressure solve")
      .value("automatic", Preconditioner::automatic)
      .value("jacobi", Preconditioner::jacobi)
      .value("amg", Preconditioner::amg)
      .value("none", Preconditioner::none);
  py::enum_<PositiveStencil>(m, "PositiveStencil", "Rows that get the positive-stencil clamp (§3.6.2)")
      .value("none", PositiveStencil::none)
      .value("all", PositiveStencil::all)
      .value("next_to_dirichlet", PositiveStencil::next_to_dirichlet);

  py::enum_<NeumannForm>(m, "NeumannForm", "How a Neumann row approximates du/dn at a wall (poisson.hpp)")
      .value("finite_difference", NeumannForm::finite_difference)
      .value("taylor", NeumannForm::taylor)
      .value("linear_extrapolation", NeumannForm::linear_extrapolation)
      .value("second_order", NeumannForm::second_order);

  using S = SolverSettings;
  py::class_<S> c(m, "SolverSettings",
                  "The flow solver's settings (solver_settings.hpp); a new object holds the defaults. "
                  "Optional settings left None are resolved by the solver from the initial state.");
  c.def(py::init<>());
  static std::vector<std::string> names;
  names.clear();
  field(c, names, "spacing", &S::spacing);
  field(c, names, "compact_radius", &S::compact_radius);
  field(c, names, "density", &S::density);
  field(c, names, "viscosity", &S::viscosity);
  c.def_property(
      "gravity", [](const S& s) { return std::vector<double>(s.gravity.begin(), s.gravity.end()); },
      [](S& s, const std::vector<double>& g) { s.gravity = array3(g, "gravity"); });
  names.emplace_back("gravity");
  field(c, names, "velocity_scheme", &S::velocity_scheme);
  field(c, names, "position_order", &S::position_order);
  field(c, names, "fixed_time_step", &S::fixed_time_step);
  field(c, names, "time_step", &S::time_step);
  field(c, names, "cfl", &S::cfl);
  field(c, names, "min_distance", &S::min_distance);
  field(c, names, "time_step_wall_pairs", &S::time_step_wall_pairs);
  field(c, names, "viscous_safety", &S::viscous_safety);
  field(c, names, "max_time_step", &S::max_time_step);
  field(c, names, "initial_time_step", &S::initial_time_step);
  field(c, names, "max_growth", &S::max_growth);
  field(c, names, "solver", &S::solver);
  field(c, names, "max_iterations", &S::max_iterations);
  field(c, names, "max_error", &S::max_error);
  field(c, names, "preconditioner", &S::preconditioner);
  field(c, names, "diagonal_shift", &S::diagonal_shift);
  field(c, names, "lambda_laplacian", &S::lambda_laplacian);
  field(c, names, "wall_neumann", &S::wall_neumann);
  field(c, names, "gradient_resolution", &S::gradient_resolution);
  field(c, names, "positive_stencil", &S::positive_stencil);
  field(c, names, "lambda_c", &S::lambda_c);
  field(c, names, "c_min", &S::c_min);
  field(c, names, "lambda_b", &S::lambda_b);
  field(c, names, "sound_speed", &S::sound_speed);
  field(c, names, "density_source", &S::density_source);
  field(c, names, "density_correction", &S::density_correction);
  field(c, names, "density_correction_tolerance", &S::density_correction_tolerance);
  field(c, names, "wall_damping_layers", &S::wall_damping_layers);
  field(c, names, "detect_free_surface", &S::detect_free_surface);
  field(c, names, "free_surface_threshold", &S::free_surface_threshold);
  field(c, names, "scan_radius", &S::scan_radius);
  field(c, names, "free_surface_offset", &S::free_surface_offset);
  field(c, names, "projection_distance", &S::projection_distance);
  field(c, names, "merge_distance", &S::merge_distance);
  field(c, names, "wall_clearance", &S::wall_clearance);
  field(c, names, "pbd_iterations", &S::pbd_iterations);
  field(c, names, "pbd_radius", &S::pbd_radius);
  field(c, names, "pbd_min_pair", &S::pbd_min_pair);
  field(c, names, "compression", &S::compression);
  field(c, names, "pbd_relaxation", &S::pbd_relaxation);
  field(c, names, "pbd_velocity", &S::pbd_velocity);
  field(c, names, "pbd_two_sided", &S::pbd_two_sided);
  // the removal box of step 15 of §4.1: None or (lo, hi)
  c.def_property(
      "domain",
      [](const S& s) -> py::object {
        if (!s.has_domain) return py::none();
        return py::make_tuple(std::vector<double>(s.domain_lo.begin(), s.domain_lo.end()),
                              std::vector<double>(s.domain_hi.begin(), s.domain_hi.end()));
      },
      [](S& s, const py::object& box) {
        if (box.is_none()) {
          s.has_domain = false;
          return;
        }
        const auto lohi = box.cast<std::pair<std::vector<double>, std::vector<double>>>();
        s.domain_lo = array3(lohi.first, "domain");
        s.domain_hi = array3(lohi.second, "domain");
        s.has_domain = true;
      });
  names.emplace_back("domain");
  c.def_static("fields", [] { return names; }, "The names of every setting, in declaration order.");
  c.def("__repr__", [](const py::object& self) {
    std::string r = "SolverSettings(";
    for (std::size_t k = 0; k < names.size(); ++k)
      r += (k ? ", " : "") + names[k] + "=" + std::string(py::repr(self.attr(names[k].c_str())));
    return r + ")";
  });
  c.def("__eq__", [](const py::object& a, const py::object& b) {
    if (!py::isinstance<S>(b)) return false;
    for (const auto& n : names)
      if (!a.attr(n.c_str()).equal(b.attr(n.c_str()))) return false;
    return true;
  });
  c.def("__copy__", [](const S& s) { return S(s); });
  c.def("__deepcopy__", [](const S& s, const py::dict&) { return S(s); });
}

}  // namespace gw::bindings
