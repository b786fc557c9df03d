// The CUDA implementation of parallel_for (see greenwater/parallel.hpp). nvcc only.
#pragma once

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

#include "greenwater/parallel.hpp"

namespace gw {

namespace cuda {
inline void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw std::runtime_error(std::string("CUDA error in ") + what + ": " + cudaGetErrorString(e));
}
}  // namespace cuda

template <class Kernel>
__global__ void launch_kernel(Index n, Kernel kernel) {
  const Index i = static_cast<Index>(blockIdx.x) * static_cast<Index>(blockDim.x) + static_cast<Index>(threadIdx.x);
  if (i < n) kernel(i);
}

/// One thread per index; the kernel functor is copied to the device by value (it holds views).
template <class Kernel>
void parallel_for(backend::Cuda, Index n, const Kernel& kernel) {
  if (n <= 0) return;
  constexpr int threads = 128;
  const int blocks = static_cast<int>((n + threads - 1) / threads);
  launch_kernel<<<blocks, threads>>>(n, kernel);
  cuda::check(cudaGetLastError(), "kernel launch");
}

template <class Kernel>
void parallel_for_dynamic(backend::Cuda b, Index n, const Kernel& kernel) {
  parallel_for(b, n, kernel);
}

}  // namespace gw
