// Fixed-size vectors and tensors on Eigen, usable in host and device code.
//
// DontAlign: an array of Vec<Dim, Real> has exactly the layout of a C-contiguous
// (N, Dim) numpy array, so positions and fields cross into Python without copies
// and without alignment requirements on the numpy buffer.
#pragma once

#include <Eigen/Core>

#include "greenwater/config.hpp"

namespace gw {

template <int Dim, class Real>
using Vec = Eigen::Matrix<Real, Dim, 1, Eigen::DontAlign>;

/// Row-major, so an array of Mat is a C-contiguous (N, Dim, Dim) numpy array with [i, a, b] = M_i(a, b).
template <int Dim, class Real>
using Mat = Eigen::Matrix<Real, Dim, Dim, Eigen::RowMajor | Eigen::DontAlign>;

/// The curl of a field in Dim dimensions: a scalar (out-of-plane component) in 2D, a vector in 3D.
template <int Dim, class Real>
struct CurlType;
template <class Real>
struct CurlType<2, Real> {
  using type = Real;
};
template <class Real>
struct CurlType<3, Real> {
  using type = Vec<3, Real>;
};
template <int Dim, class Real>
using Curl = typename CurlType<Dim, Real>::type;

/// A non-owning view of a contiguous array (std::span is C++20).
template <class T>
struct Span {
  T* data = nullptr;
  Index size = 0;
  GW_HOST_DEVICE T& operator[](Index i) const { return data[i]; }
  GW_HOST_DEVICE T* begin() const { return data; }
  GW_HOST_DEVICE T* end() const { return data + size; }
};

/// A view of one component of an array of structures (e.g. u_y of an (N, d) field) without copying.
template <class T>
struct StridedSpan {
  T* data = nullptr;
  Index size = 0;
  Index stride = 1;
  GW_HOST_DEVICE T& operator[](Index i) const { return data[static_cast<std::int64_t>(i) * stride]; }
};

}  // namespace gw
