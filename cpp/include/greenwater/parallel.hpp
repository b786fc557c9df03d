// The one launch layer: parallel_for and a deterministic parallel_sum.
//
// Solver and operator code never contains `#pragma omp` or `<<< >>>`; it calls
// parallel_for(backend, n, kernel) with a kernel functor whose `operator()(Index i)` is
// GW_HOST_DEVICE. The OpenMP implementation lives here; the CUDA one in
// cpp/cuda/parallel_cuda.cuh, included only by nvcc-compiled translation units.
//
// Reductions are deterministic: the range is cut into blocks of a fixed size (independent
// of the thread count), each block is summed in order, then the block sums in order, so a
// run reproduces bit for bit with any number of threads.
#pragma once

#include <vector>

#include "greenwater/config.hpp"

namespace gw {

namespace backend {
/// The CPU backend (always built).
struct OpenMP {};
/// The CUDA backend (built when the toolkit is found); launches live in cpp/cuda/.
struct Cuda {};
}  // namespace backend

/// A backend's name, as make_operators and compiled_backends() spell it.
constexpr const char* backend_name(backend::OpenMP) { return "openmp"; }
constexpr const char* backend_name(backend::Cuda) { return "cuda"; }

/// Loops shorter than these run on the calling thread, where a parallel region (about a
/// microsecond to wake and join the threads) costs more than the loop: per-point loops over
/// neighbours or matrix rows (tens of ns an index) from 256, streaming vector loops (a few flops
/// an index) from 4096. With one threshold of 4096 a 1 250-point dam break ran its whole step on
/// one thread (docs/decisions/037-parallel-thresholds-by-work-per-index.md).
constexpr Index parallel_threshold = 256;
constexpr Index streaming_parallel_threshold = 4096;

/// Block size of deterministic reductions. Fixed: changing it changes round-off, not results' meaning.
constexpr Index reduction_block = 2048;

template <class Kernel>
void parallel_for(backend::OpenMP, Index n, const Kernel& kernel) {
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (Index i = 0; i < n; ++i) kernel(i);
}

/// parallel_for for streaming loops (vector updates: a few flops an index).
template <class Kernel>
void parallel_for_streaming(backend::OpenMP, Index n, const Kernel& kernel) {
#pragma omp parallel for schedule(static) if (n > streaming_parallel_threshold)
  for (Index i = 0; i < n; ++i) kernel(i);
}

/// Same as parallel_for but with dynamic scheduling, for loops whose cost per index varies.
template <class Kernel>
void parallel_for_dynamic(backend::OpenMP, Index n, const Kernel& kernel) {
#pragma omp parallel for schedule(dynamic, 256) if (n > parallel_threshold)
  for (Index i = 0; i < n; ++i) kernel(i);
}

/// Sum of term(i) over [0, n), in an order that does not depend on the thread count.
template <class T, class Term>
T parallel_sum(backend::OpenMP, Index n, const Term& term) {
  const Index blocks = (n + reduction_block - 1) / reduction_block;
  std::vector<T> partial(static_cast<std::size_t>(blocks), T(0));
#pragma omp parallel for schedule(static) if (n > streaming_parallel_threshold)
  for (Index b = 0; b < blocks; ++b) {
    const Index end = (b + 1) * reduction_block < n ? (b + 1) * reduction_block : n;
    T s(0);
    for (Index i = b * reduction_block; i < end; ++i) s += term(i);
    partial[static_cast<std::size_t>(b)] = s;
  }
  T s(0);
  for (const T& p : partial) s += p;
  return s;
}

/// Threads the OpenMP backend will use (omp_get_max_threads), and a setter for tests.
int openmp_threads();
void set_openmp_threads(int n);

}  // namespace gw
