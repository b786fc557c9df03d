// Entry points of the CUDA backend (cpp/cuda/), declared only in builds with CUDA.
#pragma once

#ifdef GREENWATER_HAVE_CUDA
#include <memory>
#include <string>
#include <vector>

#include "greenwater/operators.hpp"

namespace gw::cuda {

/// Number of CUDA devices visible now (0 without a driver or device; never throws).
int device_count();
/// Name of device 0, or an explanation of why there is none.
std::string device_description();

template <int Dim, class Real>
std::unique_ptr<Operators<Dim, Real>> make_operators(std::vector<Vec<Dim, Real>> positions, Real radius,
                                                     Weighting weighting);

}  // namespace gw::cuda
#endif
