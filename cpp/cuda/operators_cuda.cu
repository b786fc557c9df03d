// The CUDA instantiation of the operators: the kernels of greenwater/kernels/ launched by
// the CUDA parallel_for, on device copies of the positions and neighbour lists. The
// neighbour search itself runs on the host (cpp/src/neighbour_search.cpp).
#include "backend_memory_cuda.cuh"
#include "greenwater/cuda_backend.hpp"
#include "greenwater/operators_impl.hpp"
#include "parallel_cuda.cuh"

namespace gw::cuda {

int device_count() {
  int n = 0;
  if (cudaGetDeviceCount(&n) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky error of a missing driver
    return 0;
  }
  return n;
}

std::string device_description() {
  int n = 0;
  const cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess) {
    cudaGetLastError();
    return std::string("no CUDA device (") + cudaGetErrorString(e) + ")";
  }
  if (n == 0) return "no CUDA device";
  cudaDeviceProp p{};
  cudaGetDeviceProperties(&p, 0);
  return std::string(p.name) + " (compute capability " + std::to_string(p.major) + "." + std::to_string(p.minor) + ")";
}

template <int Dim, class Real>
std::unique_ptr<Operators<Dim, Real>> make_operators(std::vector<Vec<Dim, Real>> positions, Real radius,
                                                     Weighting weighting) {
  return std::make_unique<BackendOperators<backend::Cuda, Dim, Real>>(std::move(positions), radius, weighting, "cuda");
}

#define GW_INSTANTIATE(D, R) \
  template std::unique_ptr<Operators<D, R>> make_operators<D, R>(std::vector<Vec<D, R>>, R, Weighting);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw::cuda

namespace gw {
#define GW_INSTANTIATE(D, R) template class BackendOperators<backend::Cuda, D, R>;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE
}  // namespace gw
