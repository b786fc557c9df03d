// Memory of a backend: owning buffers, and host arrays made visible to a backend.
//
// The OpenMP backend works on host memory, so an Input or Output is the host pointer itself
// (no copy). The CUDA specialisations (cpp/cuda/backend_memory_cuda.cuh) copy to and from
// the device. Operator code is written once against these three templates.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "greenwater/parallel.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Owning storage in backend B's memory space.
template <class B, class T>
class Buffer;

/// A read-only view in B's memory of a host vector that outlives it and does not change:
/// the host data itself on the OpenMP backend, a device copy on CUDA.
template <class B, class T>
class Mirror;

/// A read-only host array (optionally strided) visible to backend B for the object's lifetime.
template <class B, class T>
class Input;

/// A host array (optionally strided) that backend B writes; the host sees it after finish().
template <class B, class T>
class Output;

template <class T>
class Buffer<backend::OpenMP, T> {
 public:
  Buffer() = default;
  explicit Buffer(std::size_t n) : v_(n) {}
  void resize(std::size_t n) { v_.resize(n); }
  std::size_t size() const { return v_.size(); }
  T* data() { return v_.data(); }
  const T* data() const { return v_.data(); }
  void upload(const T* host, std::size_t n) { v_.assign(host, host + n); }
  void download(T* host, std::size_t n) const { std::copy_n(v_.data(), n, host); }

 private:
  std::vector<T> v_;
};

template <class T>
class Mirror<backend::OpenMP, T> {
 public:
  explicit Mirror(const std::vector<T>& host) : p_(host.data()) {}
  const T* data() const { return p_; }

 private:
  const T* p_;
};

template <class T>
class Input<backend::OpenMP, T> {
 public:
  Input(const T* host, std::size_t n, Index stride = 1) : p_(host), n_(n), stride_(stride) {}
  StridedSpan<const T> strided() const { return {p_, static_cast<Index>(n_), stride_}; }
  const T* data() const { return p_; }

 private:
  const T* p_;
  std::size_t n_;
  Index stride_;
};

template <class T>
class Output<backend::OpenMP, T> {
 public:
  Output(T* host, std::size_t n, Index stride = 1) : p_(host), n_(n), stride_(stride) {}
  StridedSpan<T> strided() { return {p_, static_cast<Index>(n_), stride_}; }
  T* data() { return p_; }
  void finish() {}

 private:
  T* p_;
  std::size_t n_;
  Index stride_;
};

}  // namespace gw
