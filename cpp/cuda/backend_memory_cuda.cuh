// Device memory for the CUDA backend: Buffer, Mirror, Input and Output (see backend_memory.hpp).
#pragma once

#include <cuda_runtime.h>

#include <vector>

#include "greenwater/backend_memory.hpp"
#include "parallel_cuda.cuh"

namespace gw {

template <class T>
class Buffer<backend::Cuda, T> {
 public:
  Buffer() = default;
  explicit Buffer(std::size_t n) { resize(n); }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  Buffer(Buffer&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr; o.n_ = 0; }
  ~Buffer() { if (p_) cudaFree(p_); }

  void resize(std::size_t n) {
    if (n == n_) return;
    if (p_) cudaFree(p_);
    p_ = nullptr;
    n_ = n;
    if (n) cuda::check(cudaMalloc(&p_, n * sizeof(T)), "cudaMalloc");
  }
  std::size_t size() const { return n_; }
  T* data() { return p_; }
  const T* data() const { return p_; }
  void upload(const T* host, std::size_t n) {
    resize(n);
    if (n) cuda::check(cudaMemcpy(p_, host, n * sizeof(T), cudaMemcpyHostToDevice), "upload");
  }
  void download(T* host, std::size_t n) const {
    if (n) cuda::check(cudaMemcpy(host, p_, n * sizeof(T), cudaMemcpyDeviceToHost), "download");
  }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

template <class T>
class Mirror<backend::Cuda, T> {
 public:
  explicit Mirror(const std::vector<T>& host) { buf_.upload(host.data(), host.size()); }
  const T* data() const { return buf_.data(); }

 private:
  Buffer<backend::Cuda, T> buf_;
};

/// Copies the host array (n elements at `stride`) to the device, keeping the stride.
template <class T>
class Input<backend::Cuda, T> {
 public:
  Input(const T* host, std::size_t n, Index stride = 1) : n_(n), stride_(stride) {
    const std::size_t span = n ? (n - 1) * static_cast<std::size_t>(stride) + 1 : 0;
    buf_.upload(host, span);
  }
  StridedSpan<const T> strided() const { return {buf_.data(), static_cast<Index>(n_), stride_}; }
  const T* data() const { return buf_.data(); }

 private:
  Buffer<backend::Cuda, T> buf_;
  std::size_t n_;
  Index stride_;
};

/// A contiguous device array; finish() copies it back and scatters it at the host stride,
/// leaving the host elements in between untouched.
template <class T>
class Output<backend::Cuda, T> {
 public:
  Output(T* host, std::size_t n, Index stride = 1) : host_(host), n_(n), stride_(stride), buf_(n) {}
  StridedSpan<T> strided() { return {buf_.data(), static_cast<Index>(n_), 1}; }
  T* data() { return buf_.data(); }
  void finish() {
    cuda::check(cudaDeviceSynchronize(), "kernel execution");
    if (stride_ == 1) {
      buf_.download(host_, n_);
      return;
    }
    std::vector<T> tmp(n_);
    buf_.download(tmp.data(), n_);
    for (std::size_t i = 0; i < n_; ++i) host_[i * static_cast<std::size_t>(stride_)] = tmp[i];
  }

 private:
  T* host_;
  std::size_t n_;
  Index stride_;
  Buffer<backend::Cuda, T> buf_;
};

}  // namespace gw
