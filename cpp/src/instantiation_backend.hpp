// Which backend a translation unit's explicit instantiations are for (not an installed header).
//
// The library's own sources instantiate for backend::OpenMP and define the non-template
// functions that go with them. cpp/cuda/fluid_solver_cuda.cu defines GW_INSTANTIATION_BACKEND
// as gw::backend::Cuda before including the same sources: it instantiates the templates for
// CUDA and leaves the non-template functions to the OpenMP build (one definition each).
#pragma once

#ifndef GW_INSTANTIATION_BACKEND
#define GW_INSTANTIATION_BACKEND ::gw::backend::OpenMP
#define GW_DEFINE_NON_TEMPLATES
#endif
