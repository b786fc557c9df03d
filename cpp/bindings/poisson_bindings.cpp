// Bindings of gw::PoissonOperator and the Krylov solvers as _core.PoissonProblem{2,3}{f,d}.
// The Python class greenwater.PoissonProblem (python/greenwater/poisson.py) validates input.
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "greenwater/krylov.hpp"
#include "greenwater/poisson.hpp"
#include "numpy_views.hpp"

namespace gw::bindings {

namespace {

/// Copies an (n,) or (n, width) array of scalar type S into a vector of T (T = S or Vec of S).
template <class T, class S = T>
std::vector<T> vector_of(const py::object& a, Index n, const char* what, int width = 0) {
  if (a.is_none()) return {};
  py::array arr = py::array::ensure(a);
  if (!arr) throw py::type_error(std::string(what) + " must be an array");
  if (!arr.dtype().is(py::dtype::of<S>()))
    throw py::type_error(std::string(what) + " has dtype " + std::string(py::str(arr.dtype())) + ", expected " +
                         std::string(py::str(py::dtype::of<S>())));
  if ((width == 0 && (arr.ndim() != 1 || arr.shape(0) != n)) || (width && (arr.ndim() != 2 || arr.shape(0) != n || arr.shape(1) != width)))
    throw py::value_error(std::string(what) + " has the wrong shape");
  if (!(arr.flags() & py::array::c_style)) throw py::value_error(std::string(what) + " must be C-contiguous");
  const T* p = static_cast<const T*>(arr.data());
  return std::vector<T>(p, p + n);
}

template <int Dim, class Real>
void bind(py::module_& m, const char* name) {
  using Op = PoissonOperator<Dim, Real>;
  using V = Vec<Dim, Real>;
  py::class_<Op>(m, name)
      .def(py::init([](Operators<Dim, Real>& ops, const py::array& kind, const py::object& normal, const py::object& parent,
                       const py::object& alpha, const py::object& beta, const py::object& beta_gradient,
                       const py::object& reaction, const std::string& variant, const std::string& lap_kernel,
                       const std::string& grad_kernel, bool positive_stencil, double diagonal_shift,
                       const std::string& neumann, double lambda_laplacian, const std::string& storage) {
             const Index n = ops.size();
             PoissonBoundary<Dim, Real> bc;
             const auto k = vector_of<std::uint8_t>(kind, n, "kind");
             for (auto v : k) bc.kind.push_back(static_cast<BoundaryCondition>(v));
             bc.normal = vector_of<V, Real>(normal, n, "normal", Dim);
             bc.parent = vector_of<Index>(parent, n, "parent");
             bc.alpha = vector_of<Real>(alpha, n, "alpha");
             PoissonCoefficients<Dim, Real> coef;
             coef.beta = vector_of<Real>(beta, n, "beta");
             coef.beta_gradient = vector_of<V, Real>(beta_gradient, n, "beta_gradient", Dim);
             coef.reaction = vector_of<Real>(reaction, n, "reaction");
             PoissonOptions opt;
             opt.laplacian = parse_laplacian(variant);
             opt.weighting = {parse_weighting(lap_kernel), parse_weighting(grad_kernel)};
             opt.positive_stencil = positive_stencil ? PositiveStencil::all : PositiveStencil::none;
             opt.diagonal_shift = diagonal_shift;
             opt.neumann = parse_neumann_form(neumann);
             opt.lambda_laplacian = lambda_laplacian;
             opt.storage = parse_poisson_storage(storage);
             py::gil_scoped_release release;
             return std::make_unique<Op>(ops, std::move(bc), std::move(coef), opt);
           }),
           py::keep_alive<1, 2>())
      .def_property_readonly("size", &Op::size)
      .def_property_readonly("matrix_free", &Op::matrix_free)
      .def_property_readonly("degenerate_rows", &Op::degenerate_rows)
      .def("unconstrained_clumps", [](const Op& a) {
        const std::vector<Index> r = a.unconstrained_clumps();
        return py::array_t<Index>(static_cast<py::ssize_t>(r.size()), r.data());
      })
      .def("apply",
           [](const Op& a, const py::array& x) {
             if (check_array<Real>(x, "x", 0) != a.size()) throw py::value_error("x must have one value per point");
             py::array_t<Real> y(a.size());
             const Real* xp = static_cast<const Real*>(x.data());
             Real* yp = y.mutable_data();
             py::gil_scoped_release release;
             a.apply(xp, yp);
             return y;
           })
      .def("diagonal",
           [](const Op& a) {
             py::array_t<Real> d(a.size());
             a.diagonal(d.mutable_data());
             return d;
           })
      .def("right_hand_side",
           [](const Op& a, const py::array& values) {
             if (check_array<Real>(values, "rhs", 0) != a.size()) throw py::value_error("rhs must have one value per point");
             py::array_t<Real> b(a.size());
             a.right_hand_side(static_cast<const Real*>(values.data()), b.mutable_data());
             return b;
           })
      .def("assemble",
           [](const Op& a) {
             CsrMatrix<Real> m;
             {
               py::gil_scoped_release release;
               m = a.assemble();
             }
             return py::make_tuple(py::array_t<Index>(static_cast<py::ssize_t>(m.offsets.size()), m.offsets.data()),
                                   py::array_t<Index>(static_cast<py::ssize_t>(m.columns.size()), m.columns.data()),
                                   py::array_t<Real>(static_cast<py::ssize_t>(m.values.size()), m.values.data()));
           })
      .def(
          "time_apply",
          [](const Op& a, bool assembled, int repeats) {
            // median seconds of one y = A x, timed in C++ (the CSR matrix is built once, untimed)
            const Index n = a.size();
            std::vector<Real> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
            for (Index i = 0; i < n; ++i) x[i] = Real(std::sin(0.001 * i));
            std::vector<double> t;
            py::gil_scoped_release release;
            CsrMatrix<Real> m;
            if (assembled) m = a.assemble();
            for (int r = 0; r < std::max(repeats, 1) + 1; ++r) {  // the first run warms caches, untimed
              const auto t0 = std::chrono::steady_clock::now();
              if (assembled) m.apply(x.data(), y.data());
              else a.apply(x.data(), y.data());
              if (r) t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
            std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
            return t[t.size() / 2];
          },
          py::arg("assembled"), py::arg("repeats"))
      .def(
          "solve",
          [](const Op& a, const py::array& b, py::array x, const std::string& method, double tol, int max_iterations,
             int restart, const std::string& preconditioner, const py::object& exact, bool matrix_free) {
            const Index n = a.size();
            if (check_array<Real>(b, "b", 0) != n || check_array<Real>(x, "x", 0) != n)
              throw py::value_error("b and x must have one value per point");
            krylov::Control c;
            c.tolerance = tol;
            c.max_iterations = max_iterations;
            c.restart = restart;
            py::array exact_arr;
            if (!exact.is_none()) {
              exact_arr = py::array::ensure(exact);
              if (check_array<Real>(exact_arr, "exact", 0) != n) throw py::value_error("exact must have one value per point");
              c.exact = exact_arr.data();
            }
            const krylov::Method meth = krylov::parse_method(method);
            if (preconditioner != "jacobi" && preconditioner != "none")
              throw py::value_error("preconditioner must be 'jacobi' or 'none'");
            const Real* bp = static_cast<const Real*>(b.data());
            Real* xp = mutable_data<Real>(x);
            krylov::Result r;
            double seconds = 0;
            {
              py::gil_scoped_release release;
              const auto t0 = std::chrono::steady_clock::now();
              auto run = [&](const auto& op) {
                if (preconditioner == "jacobi") return krylov::solve(meth, op, krylov::JacobiPreconditioner<Real>(op), bp, xp, c);
                return krylov::solve(meth, op, krylov::IdentityPreconditioner<Real>{n}, bp, xp, c);
              };
              if (matrix_free) {
                r = run(a);
              } else {
                const CsrMatrix<Real> m = a.assemble();
                r = run(m);
              }
              seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            }
            py::dict d;
            d["status"] = krylov::status_name(r.status);
            d["converged"] = r.converged();
            d["iterations"] = r.iterations;
            d["applications"] = r.applications;
            d["residual"] = r.residual;
            d["residual_history"] = py::array_t<double>(static_cast<py::ssize_t>(r.residual_history.size()), r.residual_history.data());
            d["error_history"] = py::array_t<double>(static_cast<py::ssize_t>(r.error_history.size()), r.error_history.data());
            d["message"] = r.message;
            d["seconds"] = seconds;
            return d;
          },
          py::arg("b"), py::arg("x"), py::arg("method"), py::arg("tol"), py::arg("max_iterations"), py::arg("restart"),
          py::arg("preconditioner"), py::arg("exact"), py::arg("matrix_free") = true);
}

}  // namespace

void bind_poisson(py::module_& m) {
  bind<2, float>(m, "PoissonProblem2f");
  bind<2, double>(m, "PoissonProblem2d");
  bind<3, float>(m, "PoissonProblem3f");
  bind<3, double>(m, "PoissonProblem3d");
}

}  // namespace gw::bindings
