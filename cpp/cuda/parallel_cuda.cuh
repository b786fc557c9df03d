// The CUDA implementation of parallel_for and parallel_sum (see greenwater/parallel.hpp). nvcc only.
#pragma once

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <vector>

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

template <class Kernel>
void parallel_for_streaming(backend::Cuda b, Index n, const Kernel& kernel) {
  parallel_for(b, n, kernel);
}

template <class T, class Term>
__global__ void launch_block_sums(Index n, Index blocks, Term term, T* partial) {
  const Index b = static_cast<Index>(blockIdx.x) * static_cast<Index>(blockDim.x) + static_cast<Index>(threadIdx.x);
  if (b >= blocks) return;
  const Index end = (b + 1) * reduction_block < n ? (b + 1) * reduction_block : n;
  T s(0);
  for (Index i = b * reduction_block; i < end; ++i) s += term(i);
  partial[b] = s;
}

/// Sum of term(i) over [0, n) in the order of the OpenMP parallel_sum: the same blocks of
/// reduction_block indices, each summed in index order by one thread, then the block sums in
/// block order on the host. (Bit-equal to the OpenMP sum where both compilers contract the same
/// multiply-adds; nvcc fuses them by default, --fmad=false turns that off.)
template <class T, class Term>
T parallel_sum(backend::Cuda, Index n, const Term& term) {
  if (n <= 0) return T(0);
  const Index blocks = (n + reduction_block - 1) / reduction_block;
  T* partial = nullptr;
  cuda::check(cudaMalloc(&partial, static_cast<std::size_t>(blocks) * sizeof(T)), "cudaMalloc (parallel_sum)");
  constexpr int threads = 128;
  launch_block_sums<T><<<static_cast<int>((blocks + threads - 1) / threads), threads>>>(n, blocks, term, partial);
  const cudaError_t launched = cudaGetLastError();
  std::vector<T> host(static_cast<std::size_t>(blocks));
  const cudaError_t copied =
      cudaMemcpy(host.data(), partial, static_cast<std::size_t>(blocks) * sizeof(T), cudaMemcpyDeviceToHost);
  cudaFree(partial);
  cuda::check(launched, "kernel launch (parallel_sum)");
  cuda::check(copied, "cudaMemcpy (parallel_sum)");
  T s(0);
  for (const T& p : host) s += p;
  return s;
}

}  // namespace gw
