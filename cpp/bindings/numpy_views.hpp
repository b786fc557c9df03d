// Conversions between numpy arrays and the library's views, with the checks STYLE.md asks for:
// dtype and shape are checked and reported; arrays are read in place (no copy).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "greenwater/types.hpp"

namespace gw::bindings {

namespace py = pybind11;

template <class Real>
const char* dtype_name() {
  return sizeof(Real) == 4 ? "float32" : "float64";
}

/// Requires dtype Real, C-contiguous rows of `width` scalars (width 0: a 1-D array); returns the row count.
template <class Real>
Index check_array(const py::array& a, const char* what, int width) {
  if (!a.dtype().is(py::dtype::of<Real>()))
    throw py::type_error(std::string(what) + " must have dtype " + dtype_name<Real>() + " like the points (got " +
                         std::string(py::str(a.dtype())) + "); convert it with .astype(np." + dtype_name<Real>() + ")");
  if (width == 0) {
    if (a.ndim() != 1) throw py::value_error(std::string(what) + " must be a 1-D array of one value per point");
  } else if (a.ndim() != 2 || a.shape(1) != width) {
    throw py::value_error(std::string(what) + " must have shape (N, " + std::to_string(width) + ")");
  }
  if (!(a.flags() & py::array::c_style))
    throw py::value_error(std::string(what) + " must be C-contiguous; pass np.ascontiguousarray(...)");
  return static_cast<Index>(a.shape(0));
}

template <class T>
T* mutable_data(py::array& a) {
  return static_cast<T*>(a.mutable_data());
}

}  // namespace gw::bindings
