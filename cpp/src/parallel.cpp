// Thread-count control of the OpenMP backend.
#include "greenwater/parallel.hpp"

#include <omp.h>

namespace gw {

int openmp_threads() { return omp_get_max_threads(); }

void set_openmp_threads(int n) {
  if (n > 0) omp_set_num_threads(n);
}

}  // namespace gw
