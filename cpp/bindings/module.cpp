// greenwater._core: the private compiled module. Thin, typed bindings; validation of user
// input and the public API live in python/greenwater/.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "greenwater/cuda_backend.hpp"
#include "greenwater/memory_bandwidth.hpp"
#include "greenwater/operators.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/weighting.hpp"

namespace py = pybind11;

namespace gw::bindings {
void bind_operators(py::module_& m);
void bind_poisson(py::module_& m);
void bind_settings(py::module_& m);
void bind_solver(py::module_& m);
void bind_bodies(py::module_& m);
void bind_waves(py::module_& m);
}

PYBIND11_MODULE(_core, m) {
  m.doc() = "greenwater compiled core (private; use the greenwater package)";
  m.attr("__version__") = GREENWATER_VERSION;
  py::register_exception<std::length_error>(m, "CapacityError", PyExc_MemoryError);

  m.def("compiled_backends", &gw::compiled_backends);
  m.def("available_backends", &gw::available_backends);
  m.def("cuda_device", []() -> std::string {
#ifdef GREENWATER_HAVE_CUDA
    return gw::cuda::device_description();
#else
    return "CUDA backend not built";
#endif
  });
  m.def("openmp_threads", &gw::openmp_threads);
  m.def("set_openmp_threads", &gw::set_openmp_threads, py::arg("n"));

  m.def("stream_triad_bandwidth", &gw::stream_triad_bandwidth, py::arg("n"), py::arg("repeats"),
        py::call_guard<py::gil_scoped_release>(),
        "Median bytes/s of a STREAM triad over three arrays of n doubles");

  m.def("weighting_names", [] {
    std::vector<std::string> names;
    for (int k = 0; k < static_cast<int>(gw::Weighting::count); ++k)
      names.emplace_back(gw::weighting_name(static_cast<gw::Weighting>(k)));
    return names;
  });
  m.def("laplacian_names", [] {
    std::vector<std::string> names;
    for (int k = 0; k < static_cast<int>(gw::LaplacianVariant::count); ++k)
      names.emplace_back(gw::laplacian_name(static_cast<gw::LaplacianVariant>(k)));
    return names;
  });
  m.def("default_weighting", [](const std::string& variant) {
    const gw::LaplacianWeighting w = gw::default_weighting(gw::parse_laplacian(variant));
    return py::make_tuple(gw::weighting_name(w.laplacian), gw::weighting_name(w.gradient));
  });
  m.def("weight", [](const std::string& name, double q) { return gw::weight(gw::parse_weighting(name), q); });
  m.def("weight_derivative",
        [](const std::string& name, double q) { return gw::weight_derivative(gw::parse_weighting(name), q); });
  m.def("normalisation", [](const std::string& name, int dim) { return gw::normalisation(gw::parse_weighting(name), dim); });

  gw::bindings::bind_operators(m);
  gw::bindings::bind_poisson(m);
  gw::bindings::bind_settings(m);
  gw::bindings::bind_bodies(m);
  gw::bindings::bind_waves(m);
  gw::bindings::bind_solver(m);
}
