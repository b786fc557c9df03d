// The time step of thesis §4.1: orchestration, pressure equation (§3.6), momentum (§3.7),
// advection (§3.8.1) and the adaptive time step (§3.8.4). Boundary points, free surface and
// position-based dynamics have their own files.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "greenwater/krylov.hpp"
#include "greenwater/krylov/amg.hpp"
#include "greenwater/morton.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/poisson.hpp"
#include "greenwater/solver/position_based_dynamics.hpp"

namespace gw {

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::boundary_points: return "boundary_points";
    case Phase::neighbours: return "neighbours";
    case Phase::free_surface: return "free_surface";
    case Phase::pressure_setup: return "pressure_setup";
    case Phase::krylov: return "krylov";
    case Phase::momentum: return "momentum";
    case Phase::advection: return "advection";
    case Phase::pbd: return "pbd";
    default: return "unknown";
  }
}

namespace {

using Clock = std::chrono::steady_clock;

struct PhaseTimer {
  std::array<double, static_cast<int>(Phase::count)>& times;
  Clock::time_point t0 = Clock::now();
  void lap(Phase p) {
    const auto t1 = Clock::now();
    times[static_cast<int>(p)] += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  }
};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

template <class T>
void compact(std::vector<T>& a, const std::vector<Index>& keep) {
  std::vector<T> b(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) b[k] = a[static_cast<std::size_t>(keep[k])];
  a.swap(b);
}

}  // namespace

template <int Dim, class Real>
FluidSolver<Dim, Real>::FluidSolver(SolverSettings s, std::vector<Patch<Dim, Real>> patches,
                                    std::vector<WallCondition<Dim, Real>> walls, std::vector<VecT> points,
                                    VecT initial_velocity)
    : settings_(std::move(s)), patches_(std::move(patches)), walls_(std::move(walls)) {
  const SolverSettings& st = settings_;
  require(st.spacing > 0 && std::isfinite(st.spacing), "resolution.spacing must be a positive number");
  require(st.compact_radius > 1.0, "resolution.compact_radius must exceed 1 (in units of spacing)");
  require(st.density > 0, "fluid.density must be positive");
  require(st.viscosity >= 0, "fluid.viscosity must not be negative");
  require(st.position_order >= 1 && st.position_order <= 3, "integration.position must be 1, 2 or 3");
  require(!st.fixed_time_step || st.time_step > 0, "integration.time_step.fixed must be positive");
  require(st.pbd_radius > 1.0, "reordering.radius must exceed 1 (in units of spacing)");
  require(st.free_surface_blend >= 0 && st.free_surface_blend < 1, "free_surface_blend must lie in [0, 1)");
  require(st.sound_speed >= 0 && std::isfinite(st.sound_speed),
          "divergence_damping.sound_speed must be >= 0 (m/s; 0 for incompressible)");
  require(st.wall_damping_ramp >= 0, "wall_damping_ramp must not be negative");
  require(st.preconditioner == "auto" || st.preconditioner == "jacobi" || st.preconditioner == "amg" ||
              st.preconditioner == "none",
          "pressure_solver.preconditioner must be \"auto\", \"jacobi\", \"amg\" or \"none\"");
  require(walls_.size() == patches_.size(), "one wall condition per solid patch");
  require(!points.empty(), "no fluid points: check fluid.flood_points and the patches");
  for (const auto& p : patches_) require(p.type() == PatchType::solid, "patch '" + p.name() + "' is not solid");
  krylov::parse_method(st.solver);  // throws for an unknown name
  parse_positive_stencil(st.positive_stencil);

  delta_ = Real(st.spacing);
  h_ = Real(st.compact_radius * st.spacing);
  gravity_ = VecT::Zero();
  for (int a = 0; a < Dim; ++a) gravity_[a] = Real(st.gravity[a]);
  n_fluid_ = static_cast<Index>(points.size());
  cloud_.resize(n_fluid_);
  cloud_.position = std::move(points);
  for (Index i = 0; i < n_fluid_; ++i) cloud_.velocity[i] = initial_velocity;
  velocity_previous_ = cloud_.velocity;

  // Orient every solid patch so that its normals point out of the fluid: the fluid points near it
  // must lie on the negative side, (x - closest) . n < 0.
  for (auto& patch : patches_) {
    std::vector<ClosestPoint<Dim, Real>> c(static_cast<std::size_t>(n_fluid_));
    closest_points(patch, Span<const VecT>{cloud_.position.data(), n_fluid_},
                   Span<ClosestPoint<Dim, Real>>{c.data(), n_fluid_}, Real(2) * delta_);
    Index pos = 0, neg = 0;
    for (const auto& q : c)
      if (q.found() && q.feature == Feature::interior) (q.signed_distance > 0 ? pos : neg)++;
    if (pos > neg) patch.flip();
  }
  rest_density_ = pbd_rest_density<Dim, Real>(delta_, Real(st.pbd_radius) * delta_);
  wall_weight_ = pbd_wall_weight<Dim, Real>(delta_, Real(st.pbd_radius) * delta_);
  density_.assign(static_cast<std::size_t>(n_fluid_), rest_density_);
  free_surface_.assign(static_cast<std::size_t>(n_fluid_), 0);
  free_surface_normal_.assign(static_cast<std::size_t>(n_fluid_), VecT::Zero());
}

template <int Dim, class Real>
FluidSolver<Dim, Real>::~FluidSolver() = default;

/// Adaptive step (§3.8.4): the smallest time in which two neighbours, moving with their current
/// velocities, come closer than Delta_min (3.99)-(3.100) (but not below 1/20 of the CFL step),
/// limited by the CFL bound
/// eps_c Delta / |u_i| (3.86), the explicit-viscosity bound eps_nu (1/2)^d Delta^2 / nu ((3.84), with
/// Delta^2: the bound must have units of time), an acceleration bound sqrt(0.1 Delta / |a|max) (a
/// point starting from rest moves at most Delta/20 in its first step), growth by at most
/// max_growth per step, and the user's maximum.
template <int Dim, class Real>
Real FluidSolver<Dim, Real>::choose_time_step(const NeighbourLists& nb, std::string& why) const {
  const SolverSettings& st = settings_;
  why = "fixed";
  if (st.fixed_time_step) return Real(st.time_step);
  const Index n = n_fluid_;
  const VecT* x = cloud_.position.data();
  const VecT* u = cloud_.velocity.data();
  const Index* off = nb.offsets.data();
  const Index* idx = nb.indices.data();
  const double dmin2 = std::pow(st.min_distance * double(delta_), 2);
  const double d = double(delta_);
  const bool wall_pairs = st.time_step_wall_pairs;
  const bool pair_bound = st.min_distance > 0;
  std::vector<double> limit(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> by_pair(static_cast<std::size_t>(n), 0);
  double* lim = limit.data();
  std::uint8_t* bp = by_pair.data();
  parallel_for(backend::OpenMP{}, n, [=](Index i) {
    double best = std::numeric_limits<double>::infinity();
    const double ui = double(u[i].norm());
    if (ui > 0) best = st.cfl * d / ui;  // (3.86)
    bp[i] = 0;
    for (Index k = off[i]; pair_bound && k < off[i + 1]; ++k) {
      const Index j = idx[k];
      if (!wall_pairs && j >= n) continue;
      const Eigen::Matrix<double, Dim, 1> xij = (x[i] - x[j]).template cast<double>();
      const Eigen::Matrix<double, Dim, 1> uij = (u[i] - u[j]).template cast<double>();
      const double uu = uij.squaredNorm(), xu = xij.dot(uij), xx = xij.squaredNorm();
      if (!(uu > 0) || !(xu < 0) || xx <= dmin2) continue;  // separating, or already closer (handled by PBD)
      const double disc = xu * xu + uu * (dmin2 - xx);        // (3.100)
      if (disc < 0) continue;                                 // they pass each other farther than Delta_min
      const double t = (-std::sqrt(disc) - xu) / uu;          // the smaller positive root
      if (t > 0 && t < best) {
        best = t;
        bp[i] = 1;
      }
    }
    lim[i] = best;
  });
  double dt = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < n; ++i)
    if (limit[i] < dt) {
      dt = limit[i];
      why = by_pair[i] ? "pairs" : "cfl";
    }
  auto cap = [&](double bound, const char* name) {
    if (bound < dt) {
      dt = bound;
      why = name;
    }
  };
  // The pairwise limit may cut the step to at most 1/20 of the global CFL step: at an impact two
  // points pressed to just above Delta_min would otherwise drive dt to zero (measured: the
  // Lobovsky runs stalled at dt ~ 1e-18 s); the PBD keeps such pairs apart.
  double umax = 0;
  for (Index i = 0; i < n; ++i) umax = std::max(umax, double(u[i].norm()));
  if (umax > 0 && dt < 0.05 * st.cfl * d / umax) {
    dt = 0.05 * st.cfl * d / umax;
    why = "pair_floor";
  }
  if (st.viscosity > 0) cap(st.viscous_safety * std::pow(0.5, Dim) * d * d / st.viscosity, "viscous");
  double amax = double(gravity_.norm());
  for (Index i = 0; i < n; ++i) amax = std::max(amax, double(cloud_.acceleration[i].norm()));
  if (amax > 0) cap(std::sqrt(0.1 * d / amax), "acceleration");
  if (steps_ == 0 && st.initial_time_step > 0) {
    dt = st.initial_time_step;
    why = "initial";
  }
  if (dt_previous_ > 0) cap(st.max_growth * dt_previous_, "growth");
  cap(st.max_time_step, "max");
  if (!std::isfinite(dt) || dt <= 0) dt = 0.1 * d;  // nothing moves and nothing accelerates
  return Real(dt);
}

template <int Dim, class Real>
void FluidSolver<Dim, Real>::set_fluid_velocity(const std::vector<VecT>& u) {
  if (static_cast<Index>(u.size()) != n_fluid_)
    throw std::invalid_argument("set_fluid_velocity: expected " + std::to_string(n_fluid_) + " velocities (one per fluid point), got " +
                                std::to_string(u.size()));
  for (Index i = 0; i < n_fluid_; ++i) cloud_.velocity[i] = u[i];
  velocity_previous_.assign(u.begin(), u.end());
}

template <int Dim, class Real>
StepReport FluidSolver<Dim, Real>::step(double max_dt) {
  const SolverSettings& st = settings_;
  PhaseTimer timer{phase_times_};
  StepReport rep;

  // Keep memory access local: fluid points sorted along a Morton curve every 25 steps.
  if (steps_ % 25 == 0 && n_fluid_ > 0) {
    cloud_.resize(n_fluid_);
    const std::vector<Index> order = morton_order<Dim, Real>(Span<const VecT>{cloud_.position.data(), n_fluid_}, h_);
    cloud_.reorder(order);
    std::vector<Index> o(order);
    compact(velocity_previous_, o);
    compact(density_, o);
    compact(free_surface_, o);
    compact(free_surface_normal_, o);
  }

  // ---- steps 1-4: boundary points ----
  generate_boundary_points();
  const Index nf = n_fluid_;
  const Index n = cloud_.size();
  timer.lap(Phase::boundary_points);

  // ---- step 5: neighbours (and operators on the whole cloud) ----
  const LaplacianWeighting lw = default_weighting(LaplacianVariant::sum);
  std::unique_ptr<Operators<Dim, Real>> ops = make_operators<Dim, Real>(cloud_.position, h_, lw.laplacian);
  timer.lap(Phase::neighbours);

  // ---- steps 6-7: renormalisation and free surface ----
  detect_free_surface(*ops);
  for (Index i = 0; i < nf; ++i) cloud_.kind[i] = free_surface_[i] ? PointKind::free_surface : PointKind::fluid;
  timer.lap(Phase::free_surface);

  Real dt = choose_time_step(ops->neighbours(), rep.dt_limit);
  if (double(dt) > max_dt) {
    dt = Real(max_dt);
    rep.dt_limit = "end";
  }

  // ---- steps 8-9: viscous term, divergence, PPE right-hand side ----
  std::vector<VecT> lap_u(static_cast<std::size_t>(n), VecT::Zero());
  std::vector<Real> div(static_cast<std::size_t>(n), Real(0));
  std::vector<VecT> grad_div(static_cast<std::size_t>(n), VecT::Zero());
  std::vector<std::uint8_t> lq(static_cast<std::size_t>(n));
  visit_weighting(lw.laplacian, [&](auto k) {  // (3.36), all components in one pass
    using K = decltype(k);
    parallel_for(backend::OpenMP{}, n,
                 SumVectorLaplacianKernel<Dim, Real, K>{ops->positions().data(), view(ops->neighbours()),
                                                        Real(1) / ops->radius(), cloud_.velocity.data(), lap_u.data(),
                                                        lq.data()});
  });
  // Where the Laplacian's normalising sum is degenerate, (3.36) is undefined: no viscous force on
  // such a point; where it is nearly so (all neighbours on one side, a jet tip) (3.36) is unbounded:
  // |lap u| is capped at 4 d c_max / Delta^2 (c_max the largest relative speed to a neighbour),
  // above anything a resolved velocity field has (a regular lattice gives at most 2 d c_max / Delta^2).
  for (Index i = 0; i < nf; ++i) {
    if (lq[i] & (stencil_isolated | stencil_degenerate)) {
      lap_u[i] = VecT::Zero();
      continue;
    }
    Real cmax = 0;
    const NeighbourLists& l = ops->neighbours();
    for (Index k = l.offsets[i]; k < l.offsets[i + 1]; ++k) cmax = std::max(cmax, (cloud_.velocity[i] - cloud_.velocity[l.indices[k]]).norm());
    const Real bound = Real(4 * Dim) * cmax / (delta_ * delta_);
    const Real m = lap_u[i].norm();
    if (m > bound) lap_u[i] *= bound / m;
  }
  ops->divergence(lw.gradient, cloud_.velocity.data(), div.data());  // (3.23)
  ops->gradient(lw.gradient, StridedSpan<const Real>{div.data(), n, 1}, grad_div.data());

  PoissonBoundary<Dim, Real> bc;
  bc.kind.assign(static_cast<std::size_t>(n), BoundaryCondition::interior);
  bc.normal.assign(static_cast<std::size_t>(n), VecT::Zero());
  bc.parent.assign(static_cast<std::size_t>(n), -1);
  std::vector<Real> values(static_cast<std::size_t>(n), Real(0));
  const Real rho = Real(st.density), nu = Real(st.viscosity);
  const NeighbourLists& nb = ops->neighbours();
  {
    const Index* off = nb.offsets.data();
    const Index* idx = nb.indices.data();
    const VecT* u = cloud_.velocity.data();
    const Real* dv = div.data();
    Real* val = values.data();
    const Real* sw = surface_weight_.data();
    const Real lc = Real(st.lambda_c), cmin = Real(st.c_min), d = delta_;
    const Real cap = Real(1) / dt;
    // No damping source within wall_damping_layers Delta of a wall: there the step's map of the
    // divergence, I - lambda_F dt D G L^-1, has negative eigenvalues (-0.19 in corners, 76 of 256
    // on a 16^2 box, scripts/analysis/projection_spectrum.py), so damping amplifies those modes.
    // Without the source in the first two layers the lowest eigenvalue is -0.005 (jittered
    // lattice; 0 on a regular one): the wall layers' divergence is left to the PBD.
    const Real wall_band2 = Real(st.wall_damping_layers * st.wall_damping_layers) * d * d;
    const VecT* xp = cloud_.position.data();
    const Index nfl = nf;
    // wall_damping_ramp > 0: the source fades in over that many Delta beyond the band instead of
    // switching on at its edge (points leaving a wall then feel no jump in their row)
    const Real ramp = Real(st.wall_damping_ramp) * d, band = std::sqrt(wall_band2);
    const Real reach2 = (band + ramp) * (band + ramp);
    parallel_for(backend::OpenMP{}, nf, [=](Index i) {
      if (sw[i] >= Real(1)) return;  // a Dirichlet row
      Real fade = 1;
      if (wall_band2 > 0) {
        Real nearest2 = reach2;
        for (Index k = off[i]; k < off[i + 1]; ++k)
          if (idx[k] >= nfl) nearest2 = std::min(nearest2, (xp[idx[k]] - xp[i]).squaredNorm());
        if (nearest2 < wall_band2) return;
        if (ramp > 0 && nearest2 < reach2) {
          const Real t = (std::sqrt(nearest2) - band) / ramp;
          fade = t * t * (Real(3) - Real(2) * t);
        }
      }
      Real cmax = 0;  // c_max,i of (3.70): the largest relative speed in the neighbourhood
      for (Index k = off[i]; k < off[i + 1]; ++k) cmax = std::max(cmax, (u[i] - u[idx[k]]).norm());
      // (3.70), capped at 1/dt, the full BDF1 correction (3.68) beyond which the damping overshoots
      const Real lambda_f = std::min(std::max(lc * cmax / d, cmin / d), cap);
      val[i] = fade * rho * lambda_f * dv[i];  // (3.65): lap p = rho lambda_F div u
    });
  }
  // Optional density-error source (as in density-invariant ISPH): lap p += rho kappa (1 - rho_i /
  // rho_rest) / dt^2 with the PBD density of the last step, at points with no free surface within
  // h. Divergence damping only sees the velocity; in a confined flow a region whose points drift
  // apart (a void opening) is pulled together only by this term.
  if (st.density_source > 0) {
    const Real kappa = Real(st.density_source) * rho / (dt * dt);
    for (Index i = 0; i < nf; ++i) {
      if (free_surface_[i] || i >= static_cast<Index>(density_.size())) continue;
      bool near_surface = false;
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1] && !near_surface; ++k) {
        const Index j = nb.indices[k];
        near_surface = free_surface_[j < nf ? j : cloud_.parent[j]] != 0;
      }
      if (!near_surface) values[i] += kappa * (Real(1) - density_[i] / rest_density_);
    }
  }
  const Real offset = Real(st.free_surface_offset) * delta_;
  for (Index i = 0; i < nf; ++i) {
    const Real w = surface_weight_[i];
    if (!(w > Real(0))) continue;
    const Real load = -free_surface_normal_[i].dot(gravity_);
    const Real dirichlet = rho * offset * std::max(Real(0), load);
    if (w >= Real(1)) {  // (3.53), p = p_air = 0 at the surface, offset beyond the point
      bc.kind[i] = BoundaryCondition::dirichlet;
      values[i] = dirichlet;
    } else {  // partly on the surface (free_surface_blend): pulled towards (3.53) with weight w
      if (bc.pull.empty()) {
        bc.pull.assign(static_cast<std::size_t>(n), Real(0));
        bc.pull_value.assign(static_cast<std::size_t>(n), Real(0));
      }
      bc.pull[i] = w;
      bc.pull_value[i] = dirichlet;
    }
  }
  const Real lb = Real(st.lambda_b), lv = Real(st.lambda_b_velocity);
  for (Index b = nf; b < n; ++b) {
    const Index p = cloud_.parent[b];
    const VecT nrm = cloud_.normal[b];
    if (bc.kind[p] == BoundaryCondition::dirichlet) {  // the wall under a free-surface point: at its parent's pressure
      bc.kind[b] = BoundaryCondition::dirichlet;
      values[b] = values[p];
      continue;
    }
    bc.kind[b] = BoundaryCondition::neumann;
    bc.normal[b] = nrm;
    bc.parent[b] = p;
    // (3.75): n.grad p = rho n.[f - nu curl curl u - (1 + lambda_B) dg/dt + lambda_B a], with
    // curl curl u = grad(div u) - lap u (2.23) at the parent and a the parent's last acceleration.
    // The parent's next wall-normal acceleration is then n.[(1 + lambda_B) dg/dt - lambda_B a_n], so
    // its error against dg/dt is multiplied by -lambda_B each step: lambda_B = 1 (the thesis) never
    // damps it. Measured (Lobovsky 2D, 10 mm): the impact signal flips sign every step at 1
    // (oscillation index 13), and without the positive-stencil clamp it blows up; default 0.25.
    const VecT ccu = grad_div[p] - lap_u[p];
    const VecT dgdt = cloud_.acceleration[b];
    values[b] = rho * nrm.dot(gravity_ - nu * ccu - (Real(1) + lb) * dgdt + lb * cloud_.acceleration[p]);
    // (3.74), the velocity form of the feedback: the parent's normal velocity relative to the wall
    // relaxes at the rate lambda_v / dt (it does not flip the sign of the wall-normal acceleration
    // every step as the acceleration form (3.75) does at lambda_B = 1).
    if (lv > 0) values[b] += rho * (lv / dt) * nrm.dot(cloud_.velocity[p] - cloud_.velocity[b]);
  }

  PoissonOptions popt;
  popt.diagonal_shift = st.diagonal_shift;
  popt.lambda_laplacian = st.lambda_laplacian;
  popt.positive_stencil = parse_positive_stencil(st.positive_stencil);
  bool any_dirichlet = false;
  for (auto k : bc.kind) any_dirichlet |= k == BoundaryCondition::dirichlet;
  rep.singular = !any_dirichlet;
  // All-Neumann (confined) flow, §5.2: the pressure is defined up to a constant, and a solution
  // exists only if the sources balance the wall fluxes (Gauss: sum of lap p dV = sum of dp/dn dA).
  // The discrete right-hand side does not: left alone, the shifted system's constant grows to
  // (mismatch / eps) and eps times it acts as a spurious uniform source and wall gradient
  // (measured, 50^2 cavity: a pressure level of 3e3 Pa against differences of 1e-2 Pa, interior
  // points driven to 1.7 times the lid speed). So the interior sources are shifted by their
  // mean mismatch first; the diagonal shift (1e-5) then only fixes the constant.
  if (rep.singular) {
    popt.diagonal_shift = std::max(popt.diagonal_shift, 1e-5);
    double source = 0, flux = 0;
    Index interior = 0;
    for (Index i = 0; i < nf; ++i)
      if (bc.kind[i] == BoundaryCondition::interior) {
        source += double(values[i]);
        ++interior;
      }
    for (Index b = nf; b < n; ++b)
      if (bc.kind[b] == BoundaryCondition::neumann) flux += double(values[b]);
    if (interior > 0) {
      const Real shift = Real((flux / double(delta_) - source) / double(interior));  // dA / dV = 1 / Delta
      for (Index i = 0; i < nf; ++i)
        if (bc.kind[i] == BoundaryCondition::interior) values[i] += shift;
    }
  }
  // Quasi-compressible rows: the pressure propagates at a finite speed c_S (the pressure
  // propagation velocity of (3.69)), (1 / (rho c_S^2)) Dp/Dt = -div u. Taken implicitly over the
  // step, as in an implicit-Euler acoustic step, the interior rows become
  //   lap p - (p - p_n) / (c_S dt)^2 = rho lambda_F div u          (p_n the point's last pressure).
  // A steady field (hydrostatics) is unchanged; the term vanishes as c_S -> infinity and, at a
  // fixed CFL number, as Delta -> 0. An impulsive source is spread over ~Delta / (c_S dt) steps
  // instead of being forced in one, the overshoot that §3.6.3 blames for impact oscillations.
  // The first step has no last pressure (p_n = 0, not the field's): it is solved incompressible.
  PoissonCoefficients<Dim, Real> coefficients;
  if (st.sound_speed > 0 && steps_ > 0) {
    const Real kappa = Real(1) / (Real(st.sound_speed) * Real(st.sound_speed) * dt * dt);
    coefficients.reaction.assign(static_cast<std::size_t>(n), Real(0));
    for (Index i = 0; i < nf; ++i)
      if (bc.kind[i] == BoundaryCondition::interior) {
        coefficients.reaction[i] = kappa;
        values[i] -= kappa * cloud_.pressure[i];
      }
  }
  auto poisson = std::make_unique<PoissonOperator<Dim, Real>>(*ops, bc, coefficients, popt);
  if (!rep.singular) {
    // Every clump needs a Dirichlet point (§3.6.2): a clump without one gets its representative.
    const std::vector<Index> clumps = poisson->unconstrained_clumps();
    if (!clumps.empty()) {
      for (Index r : clumps) {
        Index q = r >= nf ? cloud_.parent[r] : r;
        bc.kind[q] = BoundaryCondition::dirichlet;
        bc.normal[q] = VecT::Zero();
        bc.parent[q] = -1;
        values[q] = 0;
        if (!bc.pull.empty()) bc.pull[q] = 0;
        if (q < nf) {
          free_surface_[q] = 1;
          surface_weight_[q] = Real(1);
        }
        for (Index b = nf; b < n; ++b)
          if (bc.parent[b] == q) {
            bc.kind[b] = BoundaryCondition::dirichlet;
            bc.parent[b] = -1;
            values[b] = 0;
          }
      }
      if (!coefficients.reaction.empty())
        for (Index r : clumps) coefficients.reaction[r >= nf ? cloud_.parent[r] : r] = 0;
      poisson = std::make_unique<PoissonOperator<Dim, Real>>(*ops, bc, coefficients, popt);
    }
  }
  std::vector<Real> b(static_cast<std::size_t>(n));
  poisson->right_hand_side(values.data(), b.data());
  timer.lap(Phase::pressure_setup);

  // ---- step 10: Krylov solve, warm-started from the last pressure ----
  std::vector<Real> p(cloud_.pressure);
  for (Index i = 0; i < n; ++i)
    if (bc.kind[i] == BoundaryCondition::dirichlet) p[i] = values[i];
  krylov::Control control;
  control.tolerance = st.max_error;
  control.max_iterations = st.max_iterations;
  const krylov::Method method = krylov::parse_method(st.solver);
  krylov::Result kr;
  // A point whose gradient stencil is ill-conditioned (all neighbours nearly on a line or plane:
  // the tip of a jet, a droplet) gets no pressure force: it flies ballistically. Its ridge-
  // regularised gradient is bounded but can still be orders of magnitude off.
  std::vector<std::uint8_t> gq(static_cast<std::size_t>(n));
  std::vector<Mat<Dim, Real>> renorm(static_cast<std::size_t>(n));
  ops->renormalisation(lw.gradient, renorm.data(), nullptr, nullptr, nullptr, gq.data());
  std::vector<std::uint8_t> no_force(static_cast<std::size_t>(nf));
  for (Index i = 0; i < nf; ++i) no_force[i] = (gq[i] & (stencil_isolated | stencil_ill_conditioned)) != 0;
  // AMG only where the equation has Dirichlet points: on the confined (all-Neumann, shifted)
  // cavity it converged in 10 iterations a step but the flow went unstable at t = 18.7 s (50^2;
  // Jacobi runs to 30 s), so the singular case keeps Jacobi. auto: from 10k rows in 2D, from 50k
  // in 3D, where Jacobi's iterations (which grow with the cloud) cost more than the V-cycle
  // (measured, docs/architecture.md, session 9: 3D x1.0 at 27k, x1.1 at 64k, x1.7 at 216k rows).
  const Index amg_rows = Dim == 2 ? 10000 : 50000;
  const bool use_amg = !rep.singular && (st.preconditioner == "amg" || (st.preconditioner == "auto" && n >= amg_rows));
  if (use_amg) {
    const krylov::AmgPreconditioner<Real> amg(poisson->assemble());
    kr = krylov::solve(method, *poisson, amg, b.data(), p.data(), control);
  } else if (st.preconditioner != "none") {
    kr = krylov::solve(method, *poisson, krylov::JacobiPreconditioner<Real>(*poisson), b.data(), p.data(), control);
  } else {
    kr = krylov::solve(method, *poisson, krylov::IdentityPreconditioner<Real>{n}, b.data(), p.data(), control);
  }
  bool finite = true;
  for (Real v : p) finite &= std::isfinite(double(v));
  if (!finite) throw std::runtime_error("pressure solve produced non-finite values (" + kr.message + ") at t = " +
                                        std::to_string(time_) + " s; reduce the time step or check the case");
  rep.iterations = kr.iterations;
  rep.residual = kr.residual;
  rep.solver_status = krylov::status_name(kr.status);
  cloud_.pressure = p;
  timer.lap(Phase::krylov);

  // ---- steps 11-12: pressure gradient (3.10) and momentum (3.77), table 3.1 ----
  std::vector<VecT> grad_p(static_cast<std::size_t>(n));
  ops->gradient(lw.gradient, StridedSpan<const Real>{p.data(), n, 1}, grad_p.data());
  for (Index i = 0; i < nf; ++i)
    if (no_force[i]) grad_p[i] = VecT::Zero();
  // Nearly flat stencils (a filament of spray, a droplet of three points) pass the inverse's
  // numerical guard (sqrt(eps)) but resolve nothing across the filament: the component of (3.10)
  // there is the neighbours' tiny offsets times their pressure differences over the tiny moment.
  // Measured: Lobovsky 2D at 2.5 mm, a spray point with two neighbours on a line (moment
  // eigenvalue ratio 1e-8) got grad p = 4e8 Pa/m from 233 Pa, flew off at 80 m/s and hit the
  // corner with 300 kPa. So (3.10) is kept only along the moment's eigenvectors whose eigenvalue
  // is at least gradient_resolution times the largest (the spread across at least ~0.1 of the
  // spread along); those directions get no pressure force, as an isolated point gets none.
  if (st.gradient_resolution > 0) {
    const Real tau = Real(st.gradient_resolution);
    Mat<Dim, Real>* bm = renorm.data();
    VecT* gp = grad_p.data();
    const std::uint8_t* nfp = no_force.data();
    parallel_for(backend::OpenMP{}, nf, [=](Index i) {
      if (nfp[i]) return;
      // the renormalisation tensor B_i is the inverse moment: its eigenvalues are 1 / lambda_k
      using Plain = Eigen::Matrix<Real, Dim, Dim>;
      Eigen::SelfAdjointEigenSolver<Plain> es;
      es.computeDirect(Plain(bm[i]));  // closed form for 2x2 and 3x3
      const auto& mu = es.eigenvalues();  // ascending: mu(0) = 1 / lambda_max
      if (!(mu(Dim - 1) * tau > mu(0))) return;
      VecT g = gp[i];
      for (int k = 0; k < Dim; ++k)
        if (mu(k) * tau > mu(0)) g -= es.eigenvectors().col(k).dot(g) * es.eigenvectors().col(k);
      gp[i] = g;
    });
  }
  std::vector<VecT> u_old(cloud_.velocity.begin(), cloud_.velocity.begin() + nf);
  std::vector<VecT> a_old(cloud_.acceleration.begin(), cloud_.acceleration.begin() + nf);
  const bool history = steps_ > 0;
  const double rt = history && dt_previous_ > 0 ? double(dt) / dt_previous_ : 1.0;
  for (Index i = 0; i < nf; ++i) {
    const VecT a = -grad_p[i] / rho + nu * lap_u[i] + gravity_;  // (3.77)
    VecT un;
    if (!history || st.velocity_scheme == VelocityScheme::bdf1) {
      un = u_old[i] + dt * a;
    } else if (st.velocity_scheme == VelocityScheme::bdf2) {
      const Real c0 = Real((1 + rt) / (1 + 2 * rt)), c1 = Real(1 + rt), c2 = Real(rt * rt / (1 + rt));
      un = c0 * (dt * a + c1 * u_old[i] - c2 * velocity_previous_[i]);
    } else {
      un = u_old[i] + dt * (Real(1.5) * a - Real(0.5) * a_old[i]);
    }
    cloud_.acceleration_previous[i] = a_old[i];
    cloud_.acceleration[i] = a;
    cloud_.velocity[i] = un;
  }
  velocity_previous_ = u_old;
  timer.lap(Phase::momentum);

  // ---- step 13: advection, (3.87)-(3.89) ----
  // Order 1: x += u_{n+1} dt (3.87 with the new velocity). Order 2: (3.88) as the Taylor series
  // about the start of the step, x += [u_n + 1/2 (u_{n+1} - u_n)] dt (the velocity change over
  // the step is the discrete acceleration). Order 3: plus the jerk term 1/6 (a_{n+1} - a_n) dt^2 (3.89).
  std::vector<VecT> x_start(cloud_.position.begin(), cloud_.position.begin() + nf);
  for (Index i = 0; i < nf; ++i) {
    const VecT& un = cloud_.velocity[i];
    VecT dx;
    if (st.position_order == 1) dx = un * dt;
    else dx = (u_old[i] + Real(0.5) * (un - u_old[i])) * dt;
    if (st.position_order == 3 && history) dx += (cloud_.acceleration[i] - a_old[i]) * (dt * dt / Real(6));
    cloud_.position[i] += dx;
  }
  timer.lap(Phase::advection);

  // ---- step 14: volume conservation (§3.8.3), velocities carried to the corrected positions ----
  std::vector<VecT> fluid(cloud_.position.begin(), cloud_.position.begin() + nf);
  std::vector<VecT> walls(cloud_.position.begin() + nf, cloud_.position.end());
  for (Index k = 0; k < n - nf; ++k) walls[k] += cloud_.velocity[nf + k] * dt * Real(0);  // fixed walls
  PbdSettings<Dim, Real> ps;
  ps.radius = Real(st.pbd_radius) * delta_;
  ps.spacing = delta_;
  ps.compression = Real(st.compression);
  ps.relaxation = Real(st.pbd_relaxation);
  ps.iterations = st.pbd_iterations;
  ps.rest_density = rest_density_;
  ps.wall_weight = wall_weight_;
  // Two-sided constraint where no free-surface point is within h (> h_P): the bulk of the fluid.
  std::vector<std::uint8_t> two_sided(static_cast<std::size_t>(nf), 0);
  if (st.pbd_two_sided)
    for (Index i = 0; i < nf; ++i) {
      bool near_surface = free_surface_[i] != 0;
      for (Index k = nb.offsets[i]; k < nb.offsets[i + 1] && !near_surface; ++k) {
        const Index j = nb.indices[k];
        near_surface = j < nf ? free_surface_[j] != 0 : free_surface_[cloud_.parent[j]] != 0;
      }
      two_sided[i] = !near_surface;
    }
  ps.two_sided = two_sided.data();
  std::vector<VecT> advected(fluid);
  density_ = pbd_correct<Dim, Real>(fluid, walls, ps);
  // Optionally u(x + dx) ~ u + (grad u) dx, the first-order Taylor series (3.5) of the new
  // velocity field (its Jacobian on the step's cloud). Off by default: measured on the still-water
  // tank (Delta = H/10) it feeds back with the PBD push of points squeezed into corners (the wall
  // shear makes grad u large there) and the tank blows up within 1 s; with the points keeping
  // their velocity (the PBD moves are a small fraction of Delta) it stays at rest.
  {
    std::vector<VecT> u_all;
    std::vector<Mat<Dim, Real>> jac;
    if (st.pbd_velocity_update) {  // the Jacobian only when it is used
      u_all = cloud_.velocity;
      jac.resize(static_cast<std::size_t>(n));
      ops->jacobian(lw.gradient, u_all.data(), jac.data());
    }
    for (Index i = 0; i < nf; ++i) {
      cloud_.position[i] = fluid[i];
      const VecT shift = fluid[i] - advected[i];
      if (st.pbd_velocity_update && !free_surface_[i]) {
        // Limited (Barth-Jespersen): the carried velocity stays within the range of the
        // neighbourhood's velocities, component by component, so the update makes no new extremum.
        const VecT du = jac[i] * shift;
        VecT lo = u_all[i], hi = u_all[i];
        for (Index k = nb.offsets[i]; k < nb.offsets[i + 1]; ++k) {
          lo = lo.cwiseMin(u_all[nb.indices[k]]);
          hi = hi.cwiseMax(u_all[nb.indices[k]]);
        }
        Real phi = 1;
        for (int a = 0; a < Dim; ++a) {
          if (du[a] > Real(0)) phi = std::min(phi, (hi[a] - u_all[i][a]) / du[a]);
          else if (du[a] < Real(0)) phi = std::min(phi, (lo[a] - u_all[i][a]) / du[a]);
        }
        cloud_.velocity[i] += std::max(phi, Real(0)) * du;
      }
      // The velocity after the correction (settings.pbd_velocity). keep, the default: the PBD moves
      // points, the momentum is the pressure equation's. take_back: a correction against the
      // motion removes that velocity, down to rest; it only ever removes, so the zero-mean PBD
      // jitter becomes a drag that grows with resolution (a dam-break front 0.6 a behind at
      // T = 2.8). projection: u += dx / dt (position-based fluids); it turns the jitter into
      // spray and delays a thin front's impact (docs/decisions/pbd-velocity-and-step.md).
      VecT& u = cloud_.velocity[i];
      if (st.pbd_velocity == PbdVelocity::projection) {
        u += shift / dt;
      } else if (st.pbd_velocity == PbdVelocity::take_back) {
        const Real speed = u.norm();
        if (speed > Real(0)) {
          const VecT e = u / speed;
          const Real back = shift.dot(e) / dt;
          if (back < Real(0)) u += std::max(back, -speed) * e;
        }
      }
    }
  }
  enforce_walls(x_start);  // the boundary points stay in the cloud until the next step, for output
  rep.removed = static_cast<int>(remove_outside());
  timer.lap(Phase::pbd);

  time_ += double(dt);
  dt_previous_ = double(dt);
  ++steps_;

  rep.time = time_;
  rep.dt = double(dt);
  rep.fluid_points = static_cast<int>(n_fluid_);
  rep.boundary_points = static_cast<int>(n - nf);
  rep.free_surface_points = 0;
  for (auto f : free_surface_) rep.free_surface_points += f;
  rep.volume = fluid_volume();
  rep.kinetic_energy = kinetic_energy();
  for (Index i = 0; i < n_fluid_; ++i) rep.max_speed = std::max(rep.max_speed, double(cloud_.velocity[i].norm()));
  for (Index i = 0; i < nf; ++i)
    if (!free_surface_.empty() && i < static_cast<Index>(free_surface_.size()) && !free_surface_[i])
      rep.max_divergence = std::max(rep.max_divergence, std::abs(double(div[i])));
  return rep;
}

/// Step 15 of §4.1: points outside the domain box, or with non-finite state, are removed.
template <int Dim, class Real>
Index FluidSolver<Dim, Real>::remove_outside() {
  std::vector<Index> keep;
  keep.reserve(static_cast<std::size_t>(n_fluid_));
  for (Index i = 0; i < n_fluid_; ++i) {
    const VecT& x = cloud_.position[i];
    bool ok = x.allFinite() && cloud_.velocity[i].allFinite();
    if (ok && settings_.has_domain)
      for (int a = 0; a < Dim; ++a) ok &= x[a] >= Real(settings_.domain_lo[a]) && x[a] <= Real(settings_.domain_hi[a]);
    if (ok) keep.push_back(i);
  }
  const Index removed = n_fluid_ - static_cast<Index>(keep.size());
  if (removed == 0) return 0;
  std::vector<Index> all(keep);
  for (Index b = n_fluid_; b < cloud_.size(); ++b) all.push_back(b);
  cloud_.reorder_subset(all);
  compact(velocity_previous_, keep);
  compact(density_, keep);
  compact(free_surface_, keep);
  compact(free_surface_normal_, keep);
  n_fluid_ = static_cast<Index>(keep.size());
  removed_total_ += removed;
  return removed;
}

template <int Dim, class Real>
double FluidSolver<Dim, Real>::fluid_volume() const {
  const double cell = std::pow(double(delta_), Dim);
  double v = 0;
  for (Index i = 0; i < n_fluid_; ++i) {
    const bool fs = i < static_cast<Index>(free_surface_.size()) && free_surface_[i];
    const double r = i < static_cast<Index>(density_.size()) ? double(density_[i]) : double(rest_density_);
    v += fs || !(r > 0) ? cell : cell * double(rest_density_) / r;
  }
  return v;
}

template <int Dim, class Real>
double FluidSolver<Dim, Real>::kinetic_energy() const {
  const double cell = std::pow(double(delta_), Dim);
  double e = 0;
  for (Index i = 0; i < n_fluid_; ++i) e += 0.5 * settings_.density * cell * double(cloud_.velocity[i].squaredNorm());
  return e;
}

template <int Dim, class Real>
std::vector<Real> FluidSolver<Dim, Real>::sample_pressure(const std::vector<VecT>& at) const {
  const Index n = cloud_.size();
  std::vector<Real> out(at.size(), Real(0));
  if (at.empty() || n == 0) return out;
  const NeighbourLists nb = find_neighbours_at<Dim, Real>(Span<const VecT>{cloud_.position.data(), n},
                                                          Span<const VecT>{at.data(), static_cast<Index>(at.size())}, h_);
  const Weighting w = default_weighting(LaplacianVariant::sum).gradient;
  // Moving least squares of degree 1 about the probe, exact for linear fields (a probe on a
  // wall or near the floor has a one-sided stencil: the Shepard mean (3.4) is off by the
  // stencil's offset times the gradient, 1 % of rho g h 2 Delta above the floor of the still-water
  // tank at Delta = H/10). Falls back to the Shepard mean where the fit is singular, and is kept
  // within the range of the neighbours' values: with a few points on one side (a jet tip
  // reaching a wall probe) the extrapolated fit gave -24 kPa spikes (Lobovsky 2D, 10 mm).
  using M = Eigen::Matrix<double, Dim + 1, Dim + 1>;
  using B = Eigen::Matrix<double, Dim + 1, 1>;
  for (std::size_t q = 0; q < at.size(); ++q) {
    M a = M::Zero();
    B rhs = B::Zero();
    double sw = 0, sp = 0;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Index k = nb.offsets[q]; k < nb.offsets[q + 1]; ++k) {
      const Index j = nb.indices[k];
      const VecT d = cloud_.position[j] - at[q];
      const double wj = weight(w, double(d.norm() / h_));
      B e;
      e[0] = 1;
      for (int c = 0; c < Dim; ++c) e[c + 1] = double(d[c] / h_);
      a += wj * e * e.transpose();
      rhs += wj * double(cloud_.pressure[j]) * e;
      sw += wj;
      sp += wj * double(cloud_.pressure[j]);
      if (wj > 0) {
        lo = std::min(lo, double(cloud_.pressure[j]));
        hi = std::max(hi, double(cloud_.pressure[j]));
      }
    }
    if (!(sw > 0)) continue;
    const Eigen::JacobiSVD<M> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    out[q] = sv[Dim] > 1e-6 * sv[0] ? Real(std::clamp(double(svd.solve(rhs)[0]), lo, hi)) : Real(sp / sw);
  }
  return out;
}

template <int Dim, class Real>
std::vector<Real> FluidSolver<Dim, Real>::wave_elevation(const std::vector<VecT>& at) const {
  std::vector<Real> out(at.size(), std::numeric_limits<Real>::quiet_NaN());
  for (std::size_t q = 0; q < at.size(); ++q) {
    Real best = -std::numeric_limits<Real>::infinity();
    for (Index i = 0; i < n_fluid_; ++i) {
      const VecT& x = cloud_.position[i];
      Real r2 = 0;
      for (int a = 0; a < Dim - 1; ++a) r2 += (x[a] - at[q][a]) * (x[a] - at[q][a]);
      if (r2 < delta_ * delta_ && x[Dim - 1] > best) best = x[Dim - 1];
    }
    if (std::isfinite(double(best))) out[q] = best + Real(0.5) * delta_;
  }
  return out;
}

#define GW_INSTANTIATE(D, R) template class FluidSolver<D, R>;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
