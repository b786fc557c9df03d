// Position-based volume conservation (thesis §3.8.3); see the header for the choices.
#include "greenwater/solver/position_based_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "greenwater/kernels/position_based_dynamics.hpp"
#include "greenwater/neighbour_search.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/weighting.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

namespace {

using Kernel = weighting::WendlandC2;

/// Sum of W over the lattice points {k Delta + offset}, k in Z^d, excluding none.
template <int Dim>
double lattice_sum(double spacing, double radius, const std::array<double, Dim>& offset, int last_axis_sign) {
  const int m = static_cast<int>(std::ceil(radius / spacing)) + 1;
  double s = 0;
  std::array<int, Dim> k;
  k.fill(-m);
  for (;;) {
    double r2 = 0;
    bool keep = true;
    for (int a = 0; a < Dim; ++a) {
      const double x = k[a] * spacing + offset[a];
      r2 += x * x;
    }
    // last_axis_sign: 0 all, +1 only last coordinate > 0 side, -1 only < 0 (half lattices)
    const double z = k[Dim - 1] * spacing + offset[Dim - 1];
    if (last_axis_sign > 0 && !(z > 0)) keep = false;
    if (last_axis_sign < 0 && !(z < 0)) keep = false;
    const double q = std::sqrt(r2) / radius;
    if (keep && q < 1) s += Kernel::w(q);
    int a = 0;
    while (a < Dim && ++k[a] > m) k[a++] = -m;
    if (a == Dim) break;
  }
  return s;
}

}  // namespace

template <int Dim, class Real>
Real pbd_rest_density(Real spacing, Real radius) {
  std::array<double, Dim> o{};
  return Real(lattice_sum<Dim>(spacing, radius, o, 0));
}

template <int Dim, class Real>
Real pbd_wall_weight(Real spacing, Real radius) {
  // A point at height Delta/2 above the wall z = 0: the mirror layers it misses (z < 0, lattice
  // offset Delta/2) against the one row of wall points at z = 0 (offset -Delta/2 from it).
  // Relative to the point the fluid layers are at z = k Delta, k >= 0, the missing mirror layers
  // at z = k Delta, k < 0, and the wall row at z = -Delta/2.
  std::array<double, Dim> mirror{};
  const double missing = lattice_sum<Dim>(spacing, radius, mirror, -1);
  // wall row: relative z = -Delta/2 exactly, other axes on the lattice
  double wall = 0;
  {
    const int m = static_cast<int>(std::ceil(radius / spacing)) + 1;
    std::array<int, Dim - 1 == 0 ? 1 : Dim - 1> k{};
    for (auto& v : k) v = -m;
    for (;;) {
      double r2 = 0.25 * spacing * spacing;
      for (int a = 0; a < Dim - 1; ++a) r2 += (k[a] * spacing) * (k[a] * spacing);
      const double q = std::sqrt(r2) / radius;
      if (q < 1) wall += Kernel::w(q);
      int a = 0;
      while (a < Dim - 1 && ++k[a] > m) k[a++] = -m;
      if (a == Dim - 1) break;
    }
  }
  return wall > 0 ? Real(missing / wall) : Real(1);
}

template <int Dim, class Real, class B>
std::vector<Real> pbd_correct(std::vector<Vec<Dim, Real>>& fluid, const std::vector<Vec<Dim, Real>>& walls,
                              const PbdSettings<Dim, Real>& s) {
  using V = Vec<Dim, Real>;
  const Index nf = static_cast<Index>(fluid.size());
  const Index nw = static_cast<Index>(walls.size());
  const Index nx = s.fixed_fluid ? s.fixed_fluid_count : 0;
  std::vector<V> x(fluid);
  if (nx > 0) x.insert(x.end(), s.fixed_fluid, s.fixed_fluid + nx);
  x.insert(x.end(), walls.begin(), walls.end());
  const Index n = nf + nx + nw;
  const Real h = s.radius;
  const NeighbourLists nb = find_neighbours<Dim, Real>(Span<const V>{x.data(), n}, Real(1.25) * h);
  const Index* off = nb.offsets.data();
  const Real inv_rest = Real(1) / s.rest_density;
  const Real target = s.compression * s.rest_density;
  const Real eps = s.relaxation / (s.spacing * s.spacing);
  const Real max_step = s.max_step > 0 ? s.max_step : Real(0.25) * s.spacing;
  const Real ww = s.wall_weight;
  const std::uint8_t* two_sided = s.two_sided;
  std::vector<Real> rho(static_cast<std::size_t>(nf)), lambda(static_cast<std::size_t>(n), Real(0));
  // grad_i W_ij / (rho_rest r_ij) of each pair, from the constraint pass, reused by the position
  // update of the same iteration (the positions do not change in between)
  std::vector<Real> pair_factor(static_cast<std::size_t>(off[nf]));
  std::vector<V> dx(static_cast<std::size_t>(nf));
  const PbdCloud<Dim, Real> cloud{x.data(), view(nb), nf, h, ww, nf + nx};
  for (int it = 0; it < s.iterations; ++it) {
    // (3.96)-(3.97): the density (3.92), then lambda_i from the constraint and its gradients, in
    // one pass over the pairs; (3.98): the position update from the point's and its fluid
    // neighbours' lambdas
    parallel_for(B{}, nf, PbdConstraintKernel<Dim, Real>{cloud, inv_rest, target, eps, two_sided, rho.data(),
                                                         lambda.data(), pair_factor.data()});
    parallel_for(B{}, nf, PbdDisplacementKernel<Dim, Real>{cloud, inv_rest, max_step, s.min_pair, lambda.data(), pair_factor.data(), dx.data()});
    parallel_for_streaming(B{}, nf, PbdMoveKernel<Dim, Real>{dx.data(), x.data()});
  }
  parallel_for(B{}, nf, PbdDensityKernel<Dim, Real>{cloud, rho.data()});
  std::copy(x.begin(), x.begin() + nf, fluid.begin());
  return rho;
}

#ifdef GW_DEFINE_NON_TEMPLATES
#define GW_INSTANTIATE(D, R)               \
  template R pbd_rest_density<D, R>(R, R); \
  template R pbd_wall_weight<D, R>(R, R);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE
#endif

#define GW_INSTANTIATE(D, R)                                                                                    \
  template std::vector<R> pbd_correct<D, R, GW_INSTANTIATION_BACKEND>(std::vector<Vec<D, R>>&,                \
                                                                      const std::vector<Vec<D, R>>&,          \
                                                                      const PbdSettings<D, R>&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
