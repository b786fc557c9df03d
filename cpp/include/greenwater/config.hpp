// greenwater: compile-time configuration shared by host and device code.
#pragma once

#include <cstdint>

#if defined(__CUDACC__)
#define GW_HOST_DEVICE __host__ __device__
#else
#define GW_HOST_DEVICE
#endif

namespace gw {

/// Index of a point or a neighbour entry. 32 bits: 2^31 points is beyond one node's memory.
using Index = std::int32_t;

}  // namespace gw
