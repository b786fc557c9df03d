// _core.waves: the wave theories of greenwater/waves/wave_field.hpp, evaluated over (N, 3) arrays of
// (x, y, z) points (python/greenwater/waves.py maps a case's (N, dimensions) points onto them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "greenwater/waves/wave_field.hpp"

namespace py = pybind11;

namespace gw::bindings {

namespace {

using waves::Vec3d;
using waves::WaveField;
using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

void check_points(const Points& x) {
  if (x.ndim() != 2 || x.shape(1) != 3) throw py::value_error("points must have shape (N, 3)");
}

py::array_t<double> scalar_over(const WaveField& f, const Points& x, double t,
                                double (WaveField::*member)(const Vec3d&, double) const) {
  check_points(x);
  const py::ssize_t n = x.shape(0);
  py::array_t<double> out(n);
  auto r = x.unchecked<2>();
  auto o = out.mutable_unchecked<1>();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) o(i) = (f.*member)(Vec3d(r(i, 0), r(i, 1), r(i, 2)), t);
  }
  return out;
}

py::array_t<double> vector_over(const WaveField& f, const Points& x, double t,
                                Vec3d (WaveField::*member)(const Vec3d&, double) const) {
  check_points(x);
  const py::ssize_t n = x.shape(0);
  py::array_t<double> out({n, py::ssize_t(3)});
  auto r = x.unchecked<2>();
  auto o = out.mutable_unchecked<2>();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Vec3d v = (f.*member)(Vec3d(r(i, 0), r(i, 1), r(i, 2)), t);
      for (int a = 0; a < 3; ++a) o(i, a) = v[a];
    }
  }
  return out;
}

waves::Stretching stretching_of(const std::string& s) {
  if (s == "wheeler") return waves::Stretching::wheeler;
  if (s == "none") return waves::Stretching::none;
  throw py::value_error("stretching must be 'wheeler' or 'none', not '" + s + "'");
}

waves::Spectrum spectrum_of(const std::string& s) {
  if (s == "jonswap") return waves::Spectrum::jonswap;
  if (s == "pierson_moskowitz") return waves::Spectrum::pierson_moskowitz;
  throw py::value_error("spectrum must be 'jonswap' or 'pierson_moskowitz', not '" + s + "'");
}

/// A regular wave's class: built from height, period, depth, direction, phase, stretching, gravity.
template <class W>
py::class_<W, WaveField, std::shared_ptr<W>> bind_regular(py::module_& m, const char* name) {
  py::class_<W, WaveField, std::shared_ptr<W>> c(m, name);
  c.def(py::init([](double h, double T, double d, double dir, double ph, const std::string& s, double g) {
         return std::make_shared<W>(h, T, d, dir, ph, stretching_of(s), g);
       }),
       py::arg("height"), py::arg("period"), py::arg("depth"), py::arg("direction"), py::arg("phase"),
       py::arg("stretching"), py::arg("gravity"))
      .def_property_readonly("wavelength", &W::wavelength)
      .def_property_readonly("wavenumber", &W::wavenumber)
      .def_property_readonly("phase_speed", &W::phase_speed);
  return c;
}

}  // namespace

void bind_waves(py::module_& parent) {
  py::module_ m = parent.def_submodule("waves", "Wave theories (wave_field.hpp); points are (N, 3) arrays (x, y, z up)");
  py::class_<WaveField, std::shared_ptr<WaveField>>(m, "WaveField")
      .def("elevation", [](const WaveField& f, const Points& x, double t) { return scalar_over(f, x, t, &WaveField::elevation); })
      .def("velocity", [](const WaveField& f, const Points& x, double t) { return vector_over(f, x, t, &WaveField::velocity); })
      .def("acceleration",
           [](const WaveField& f, const Points& x, double t) { return vector_over(f, x, t, &WaveField::acceleration); })
      .def("dynamic_pressure",
           [](const WaveField& f, const Points& x, double t) { return scalar_over(f, x, t, &WaveField::dynamic_pressure); });
  bind_regular<waves::Airy>(m, "Airy");
  bind_regular<waves::Stokes2>(m, "Stokes2").def_property_readonly("ursell", &waves::Stokes2::ursell);
  py::class_<waves::StreamFunctionWave, WaveField, std::shared_ptr<waves::StreamFunctionWave>>(m, "StreamFunctionWave")
      .def(py::init([](double k, double c, double d, std::vector<double> B, std::vector<double> E, double R, double dir,
                       double ph, double g) {
             return std::make_shared<waves::StreamFunctionWave>(k, c, d, std::move(B), std::move(E), R, dir, ph, g);
           }),
           py::arg("wavenumber"), py::arg("phase_speed"), py::arg("depth"), py::arg("B"), py::arg("E"),
           py::arg("bernoulli"), py::arg("direction"), py::arg("phase"), py::arg("gravity"))
      .def_property_readonly("wavelength", &waves::StreamFunctionWave::wavelength)
      .def_property_readonly("wavenumber", &waves::StreamFunctionWave::wavenumber)
      .def_property_readonly("phase_speed", &waves::StreamFunctionWave::phase_speed)
      .def_property_readonly("period", &waves::StreamFunctionWave::period);
  py::class_<waves::LatticeField, WaveField, std::shared_ptr<waves::LatticeField>>(m, "LatticeField")
      .def(py::init([](std::vector<double> t, std::vector<double> x, std::vector<double> y, std::vector<double> z,
                       std::vector<double> eta, std::vector<double> u, std::vector<double> p) {
             try {
               return std::make_shared<waves::LatticeField>(std::move(t), std::move(x), std::move(y), std::move(z),
                                                            std::move(eta), std::move(u), std::move(p));
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("t"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("eta"), py::arg("velocity"),
           py::arg("pressure"));
  py::class_<waves::UniformCurrent, WaveField, std::shared_ptr<waves::UniformCurrent>>(m, "UniformCurrent")
      .def(py::init([](double u, double v, double w) { return std::make_shared<waves::UniformCurrent>(Vec3d(u, v, w)); }),
           py::arg("u"), py::arg("v"), py::arg("w"));
  py::class_<waves::Ramp, WaveField, std::shared_ptr<waves::Ramp>>(m, "Ramp")
      .def(py::init([](const std::shared_ptr<WaveField>& field, double duration) {
             return std::make_shared<waves::Ramp>(field, duration);
           }),
           py::arg("field"), py::arg("duration"))
      .def("factor", &waves::Ramp::factor, py::arg("t"));
  py::class_<waves::Sum, WaveField, std::shared_ptr<waves::Sum>>(m, "Sum")
      .def(py::init([](const std::vector<std::shared_ptr<WaveField>>& fields) {
             return std::make_shared<waves::Sum>(std::vector<std::shared_ptr<const WaveField>>(fields.begin(), fields.end()));
           }),
           py::arg("fields"));
  py::class_<waves::Irregular, WaveField, std::shared_ptr<waves::Irregular>>(m, "Irregular")
      .def(py::init([](const std::vector<double>& amplitude, const std::vector<double>& omega,
                       const std::vector<double>& wavenumber, const std::vector<double>& phase,
                       const std::vector<double>& direction, double depth, const std::string& s, double g) {
             const std::size_t n = amplitude.size();
             if (omega.size() != n || wavenumber.size() != n || phase.size() != n || direction.size() != n)
               throw py::value_error("wave components: amplitude, omega, wavenumber, phase and direction need one entry each");
             std::vector<waves::WaveComponent> c(n);
             for (std::size_t i = 0; i < n; ++i) c[i] = {amplitude[i], omega[i], wavenumber[i], phase[i], direction[i]};
             return std::make_shared<waves::Irregular>(std::move(c), depth, stretching_of(s), g);
           }),
           py::arg("amplitude"), py::arg("omega"), py::arg("wavenumber"), py::arg("phase"), py::arg("direction"),
           py::arg("depth"), py::arg("stretching"), py::arg("gravity"));
  m.def(
      "sea_state",
      [](const std::string& spectrum, double hs, double tp, double depth, int n, std::uint64_t seed, double gamma,
         double direction, double lo, double hi, double g) {
        const auto c = waves::sea_state(spectrum_of(spectrum), hs, tp, depth, n, seed, gamma, direction, lo, hi, g);
        std::vector<double> a, w, k, p, d;
        for (const auto& x : c) {
          a.push_back(x.amplitude);
          w.push_back(x.omega);
          k.push_back(x.wavenumber);
          p.push_back(x.phase);
          d.push_back(x.direction);
        }
        return py::dict(py::arg("amplitude") = a, py::arg("omega") = w, py::arg("wavenumber") = k, py::arg("phase") = p,
                        py::arg("direction") = d);
      },
      py::arg("spectrum"), py::arg("hs"), py::arg("tp"), py::arg("depth"), py::arg("n"), py::arg("seed"), py::arg("gamma"),
      py::arg("direction"), py::arg("omega_lo"), py::arg("omega_hi"), py::arg("gravity"));
  m.def(
      "spectral_density",
      [](const std::string& spectrum, const std::vector<double>& omega, double hs, double tp, double gamma) {
        return waves::spectral_density(spectrum_of(spectrum), omega, hs, tp, gamma);
      },
      py::arg("spectrum"), py::arg("omega"), py::arg("hs"), py::arg("tp"), py::arg("gamma"));
  m.def("wavenumber", &waves::wavenumber, py::arg("omega"), py::arg("depth"), py::arg("gravity"));
}

}  // namespace gw::bindings
