// The CUDA instantiation of the flow solver's whole step: FluidSolver<D, R, backend::Cuda>, its
// phases, PoissonOperator, the pressure operator's Krylov methods and the AMG, all launched by
// the CUDA parallel_for / parallel_sum. The sources are the OpenMP build's, included with
// GW_INSTANTIATION_BACKEND set to backend::Cuda (cpp/src/instantiation_backend.hpp), so the two
// instantiations cannot drift; the non-template functions stay in the OpenMP build.
//
// This compiles (CI builds it); it does not run yet: the solver's state is std::vector, host
// memory, and the kernels dereference it. The storage comes with the issue that runs it
// (docs/decisions/015-cuda-step-instantiation.md).
#include "backend_memory_cuda.cuh"
#include "parallel_cuda.cuh"

#define GW_INSTANTIATION_BACKEND ::gw::backend::Cuda
#include "../src/instantiation_backend.hpp"

#include "../src/poisson.cpp"
#include "../src/solver/advection.cpp"
#include "../src/solver/bodies.cpp"
#include "../src/solver/boundary_points.cpp"
#include "../src/solver/checkpoint.cpp"
#include "../src/solver/cleanup.cpp"
#include "../src/solver/fluid_solver.cpp"
#include "../src/solver/free_surface.cpp"
#include "../src/solver/inflow.cpp"
#include "../src/solver/momentum.cpp"
#include "../src/solver/momentum_source.cpp"
#include "../src/solver/neighbours.cpp"
#include "../src/solver/point_order.cpp"
#include "../src/solver/position_based_dynamics.cpp"
#include "../src/solver/pressure_boundary.cpp"
#include "../src/solver/pressure_equation.cpp"
#include "../src/solver/pressure_solve.cpp"
#include "../src/solver/pressure_sources.cpp"
#include "../src/solver/relaxation.cpp"
#include "../src/solver/sampling.cpp"
#include "../src/solver/settling.cpp"
#include "../src/solver/time_step.cpp"
#include "../src/solver/viscous_term.cpp"
#include "../src/solver/volume_conservation.cpp"
