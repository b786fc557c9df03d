// Bindings of gw::Operators<Dim, Real> as _core.Operators{2,3}{f,d}. The Python class
// greenwater.Operators (python/greenwater/operators.py) validates arguments and picks one.
#include <pybind11/stl.h>

#include "greenwater/morton.hpp"
#include "greenwater/operators.hpp"
#include "numpy_views.hpp"

namespace gw::bindings {

namespace {

template <int Dim, class Real>
std::vector<Vec<Dim, Real>> to_positions(const py::array& points) {
  const Index n = check_array<Real>(points, "points", Dim);
  const auto* p = static_cast<const Vec<Dim, Real>*>(points.data());
  return std::vector<Vec<Dim, Real>>(p, p + n);
}

/// A numpy view of a vector owned by `owner` (zero copy; the owner is kept alive).
template <class T>
py::array view_of(const std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
}

template <class Real>
StridedSpan<const Real> scalar_field(const py::array& f, Index n, const char* what) {
  if (!f.dtype().is(py::dtype::of<Real>()))
    throw py::type_error(std::string(what) + " must have dtype " + dtype_name<Real>() + " like the points");
  if (f.ndim() != 1 || f.shape(0) != n)
    throw py::value_error(std::string(what) + " must have shape (" + std::to_string(n) + ",)");
  if (f.strides(0) % static_cast<py::ssize_t>(sizeof(Real)) != 0 || f.strides(0) <= 0)
    throw py::value_error(std::string(what) + " has an unsupported memory layout; pass np.ascontiguousarray(...)");
  return {static_cast<const Real*>(f.data()), n, static_cast<Index>(f.strides(0) / sizeof(Real))};
}

template <int Dim, class Real>
void bind(py::module_& m, const char* name) {
  using Ops = Operators<Dim, Real>;
  using V = Vec<Dim, Real>;
  using M = Mat<Dim, Real>;
  using C = Curl<Dim, Real>;
  constexpr py::ssize_t d = Dim;
  constexpr py::ssize_t curl_width = Dim == 2 ? 1 : 3;

  py::class_<Ops>(m, name)
      .def(py::init([](const py::array& points, double radius, const std::string& kernel, const std::string& backend) {
             std::vector<V> x = to_positions<Dim, Real>(points);
             py::gil_scoped_release release;
             return make_operators<Dim, Real>(std::move(x), Real(radius), parse_weighting(kernel), backend);
           }),
           py::arg("points"), py::arg("radius"), py::arg("kernel"), py::arg("backend"))
      .def_property_readonly("size", &Ops::size)
      .def_property_readonly("radius", &Ops::radius)
      .def_property_readonly("backend", &Ops::backend)
      .def_property_readonly("kernel", [](const Ops& o) { return weighting_name(o.weighting()); })
      .def("neighbours",
           [](py::object self) {
             const Ops& o = self.cast<const Ops&>();
             return py::make_tuple(view_of(o.neighbours().offsets, self), view_of(o.neighbours().indices, self));
           })
      .def("renormalisation",
           [](Ops& o, const std::string& kernel) {
             const py::ssize_t n = o.size();
             py::array_t<Real> b({n, d, d}), off({n, d}), bo({n, d}), inv_omega({n});
             py::array_t<std::uint8_t> q({n});
             {
               py::gil_scoped_release release;
               o.renormalisation(parse_weighting(kernel), reinterpret_cast<M*>(b.mutable_data()),
                                 reinterpret_cast<V*>(off.mutable_data()), reinterpret_cast<V*>(bo.mutable_data()),
                                 inv_omega.mutable_data(), q.mutable_data());
             }
             return py::make_tuple(b, off, bo, inv_omega, q);
           })
      .def("gradient",
           [](Ops& o, const py::array& f, const std::string& kernel) {
             const StridedSpan<const Real> fv = scalar_field<Real>(f, o.size(), "f");
             py::array_t<Real> out({py::ssize_t(o.size()), d});
             py::gil_scoped_release release;
             o.gradient(parse_weighting(kernel), fv, reinterpret_cast<V*>(out.mutable_data()));
             return out;
           })
      .def("jacobian",
           [](Ops& o, const py::array& u, const std::string& kernel) {
             if (check_array<Real>(u, "u", Dim) != o.size()) throw py::value_error("u must have one row per point");
             py::array_t<Real> out({py::ssize_t(o.size()), d, d});
             {
               py::gil_scoped_release release;
               o.jacobian(parse_weighting(kernel), static_cast<const V*>(u.data()), reinterpret_cast<M*>(out.mutable_data()));
             }
             return out;  // out[i, a, b] = d u_a / d x_b
           })
      .def("divergence",
           [](Ops& o, const py::array& u, const std::string& kernel) {
             if (check_array<Real>(u, "u", Dim) != o.size()) throw py::value_error("u must have one row per point");
             py::array_t<Real> out({py::ssize_t(o.size())});
             py::gil_scoped_release release;
             o.divergence(parse_weighting(kernel), static_cast<const V*>(u.data()), out.mutable_data());
             return out;
           })
      .def("curl",
           [](Ops& o, const py::array& u, const std::string& kernel) {
             if (check_array<Real>(u, "u", Dim) != o.size()) throw py::value_error("u must have one row per point");
             py::array_t<Real> out = curl_width == 1 ? py::array_t<Real>({py::ssize_t(o.size())})
                                                     : py::array_t<Real>({py::ssize_t(o.size()), curl_width});
             py::gil_scoped_release release;
             o.curl(parse_weighting(kernel), static_cast<const V*>(u.data()), reinterpret_cast<C*>(out.mutable_data()));
             return out;
           })
      .def("laplacian",
           [](Ops& o, const py::array& f, const std::string& variant, const std::string& lap_kernel,
              const std::string& grad_kernel, py::array out, py::array quality) {
             const StridedSpan<const Real> fv = scalar_field<Real>(f, o.size(), "f");
             const StridedSpan<const Real> ov0 = scalar_field<Real>(out, o.size(), "out");
             const StridedSpan<Real> ov{const_cast<Real*>(ov0.data), ov0.size, ov0.stride};
             if (!quality.dtype().is(py::dtype::of<std::uint8_t>()) || quality.ndim() != 1 || quality.shape(0) != o.size() ||
                 !(quality.flags() & py::array::c_style))
               throw py::value_error("quality must be a contiguous uint8 array of one flag per point");
             const LaplacianWeighting w{parse_weighting(lap_kernel), parse_weighting(grad_kernel)};
             const LaplacianVariant v = parse_laplacian(variant);
             std::uint8_t* q = mutable_data<std::uint8_t>(quality);
             py::gil_scoped_release release;
             o.laplacian(v, w, fv, ov, q);
           },
           py::arg("f"), py::arg("variant"), py::arg("kernel"), py::arg("gradient_kernel"), py::arg("out"),
           py::arg("quality"))
      .def("neighbourhood_volume",
           [](Ops& o, const std::string& kernel) {
             py::array_t<Real> out({py::ssize_t(o.size())});
             py::gil_scoped_release release;
             o.neighbourhood_volume(parse_weighting(kernel), out.mutable_data());
             return out;
           })
      .def("interpolate",
           [](Ops& o, const py::array& f, const py::array& at, const std::string& kernel, py::array out, py::array quality) {
             const StridedSpan<const Real> fv = scalar_field<Real>(f, o.size(), "f");
             const Index m = check_array<Real>(at, "at", Dim);
             const StridedSpan<const Real> ov0 = scalar_field<Real>(out, m, "out");
             const StridedSpan<Real> ov{const_cast<Real*>(ov0.data), ov0.size, ov0.stride};
             if (!quality.dtype().is(py::dtype::of<std::uint8_t>()) || quality.ndim() != 1 || quality.shape(0) != m)
               throw py::value_error("quality must be a uint8 array of one flag per location");
             std::uint8_t* q = mutable_data<std::uint8_t>(quality);
             const Span<const V> where{static_cast<const V*>(at.data()), m};
             py::gil_scoped_release release;
             o.interpolate(parse_weighting(kernel), fv, where, ov, q);
           })
      .def("time_laplacian",
           [](Ops& o, const py::array& f, const std::string& variant, const std::string& lap_kernel,
              const std::string& grad_kernel, int repeats) {
             if (check_array<Real>(f, "f", 0) != o.size()) throw py::value_error("f must have one value per point");
             const LaplacianWeighting w{parse_weighting(lap_kernel), parse_weighting(grad_kernel)};
             const LaplacianVariant v = parse_laplacian(variant);
             const Real* fp = static_cast<const Real*>(f.data());
             py::gil_scoped_release release;
             return o.time_laplacian(v, w, fp, repeats);
           });

  const std::string suffix = std::string(name).substr(std::string("Operators").size());  // "2d", ...
  m.def(("morton_order" + suffix).c_str(), [](const py::array& points, double cell_size) {
    const Index n = check_array<Real>(points, "points", Dim);
    std::vector<Index> order;
    {
      py::gil_scoped_release release;
      order = morton_order<Dim, Real>(Span<const V>{static_cast<const V*>(points.data()), n}, Real(cell_size));
    }
    return py::array_t<Index>(static_cast<py::ssize_t>(order.size()), order.data());
  });
  m.def(("find_neighbours" + suffix).c_str(), [](const py::array& points, double radius) {
    const Index n = check_array<Real>(points, "points", Dim);
    NeighbourLists l;
    {
      py::gil_scoped_release release;
      l = find_neighbours<Dim, Real>(Span<const V>{static_cast<const V*>(points.data()), n}, Real(radius));
    }
    return py::make_tuple(py::array_t<Index>(static_cast<py::ssize_t>(l.offsets.size()), l.offsets.data()),
                          py::array_t<Index>(static_cast<py::ssize_t>(l.indices.size()), l.indices.data()));
  });
  m.def(("find_neighbours_brute_force" + suffix).c_str(), [](const py::array& points, double radius) {
    const Index n = check_array<Real>(points, "points", Dim);
    const NeighbourLists l =
        find_neighbours_brute_force<Dim, Real>(Span<const V>{static_cast<const V*>(points.data()), n}, Real(radius));
    return py::make_tuple(py::array_t<Index>(static_cast<py::ssize_t>(l.offsets.size()), l.offsets.data()),
                          py::array_t<Index>(static_cast<py::ssize_t>(l.indices.size()), l.indices.data()));
  });
}

}  // namespace

void bind_operators(py::module_& m) {
  bind<2, float>(m, "Operators2f");
  bind<2, double>(m, "Operators2d");
  bind<3, float>(m, "Operators3f");
  bind<3, double>(m, "Operators3d");
}

}  // namespace gw::bindings
