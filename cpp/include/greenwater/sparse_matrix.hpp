// A compressed-sparse-row matrix: the assembled form of an operator, for tests, for direct
// solvers and for users who want to inspect the system (exported to scipy.sparse).
#pragma once

#include <vector>

#include "greenwater/parallel.hpp"

namespace gw {

/// B: the backend whose parallel_for applies it (the storage is host vectors for now).
template <class Real, class B = backend::OpenMP>
struct CsrMatrix {
  using backend_type = B;
  Index rows = 0;
  std::vector<Index> offsets{0};
  std::vector<Index> columns;
  std::vector<Real> values;

  Index size() const { return rows; }

  /// y = A x
  void apply(const Real* x, Real* y) const {
    const Index* o = offsets.data();
    const Index* c = columns.data();
    const Real* v = values.data();
    parallel_for(B{}, rows, [=] GW_HOST_DEVICE(Index i) {
      Real s(0);
      for (Index k = o[i]; k < o[i + 1]; ++k) s += v[k] * x[c[k]];
      y[i] = s;
    });
  }

  void diagonal(Real* d) const {
    for (Index i = 0; i < rows; ++i) {
      d[i] = Real(0);
      for (Index k = offsets[i]; k < offsets[i + 1]; ++k)
        if (columns[k] == i) d[i] += values[k];
    }
  }
};

}  // namespace gw
