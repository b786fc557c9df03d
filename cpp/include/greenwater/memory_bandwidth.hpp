// A STREAM-like triad (a = b + s c) on the OpenMP backend: the machine's sustainable memory
// bandwidth, the yardstick for the bandwidth that the operator kernels achieve.
#pragma once

#include <cstddef>

namespace gw {

/// Median over `repeats` of the bandwidth in bytes per second of a triad over three arrays of
/// n doubles (24 n bytes moved a pass, counting no write-allocate traffic, as STREAM does).
double stream_triad_bandwidth(std::size_t n, int repeats);

}  // namespace gw
