// The time step of thesis §4.1 as its sequence of phases, each in its own file under
// cpp/src/solver/ (see fluid_solver.hpp); the constructor and the step's report.
#include "greenwater/solver/fluid_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "greenwater/krylov.hpp"
#include "greenwater/operators_impl.hpp"
#include "greenwater/solver/position_based_dynamics.hpp"
#include "solver_internal.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

using detail::require;

namespace {

/// The unset sound_speed: c_S = 20 sqrt(g H), H the fluid's extent along gravity; 0 without gravity.
/// A column of height H reaches 2 sqrt(g H), so the Mach number stays near 0.1 and the rows'
/// compressibility, O(Ma^2), leaves the flow unchanged (docs/decisions/025-sound-speed-mach-0.1.md).
template <int Dim, class Real>
double gravity_wave_sound_speed(const std::vector<Vec<Dim, Real>>& points, const std::array<double, 3>& gravity) {
  double gn = 0;
  for (int a = 0; a < Dim; ++a) gn += gravity[a] * gravity[a];
  gn = std::sqrt(gn);
  if (gn == 0 || points.empty()) return 0.0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& x : points) {
    double z = 0;
    for (int a = 0; a < Dim; ++a) z += double(x[a]) * (-gravity[a] / gn);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  return 20.0 * std::sqrt(gn * (hi - lo));
}

}  // namespace

#ifdef GW_DEFINE_NON_TEMPLATES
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
    case Phase::bodies: return "bodies";
    case Phase::inflow: return "inflow";
    default: return "unknown";
  }
}
#endif

template <int Dim, class Real, class B>
FluidSolver<Dim, Real, B>::FluidSolver(SolverSettings s, std::vector<Patch<Dim, Real>> patches,
                                    std::vector<WallCondition<Dim, Real>> walls, std::vector<VecT> points,
                                    VecT initial_velocity)
    : settings_(std::move(s)), patches_(std::move(patches)), walls_(std::move(walls)) {
  SolverSettings& st = settings_;
  require(st.spacing > 0 && std::isfinite(st.spacing), "SolverSettings.spacing must be a positive number");
  require(st.compact_radius > 1.0, "SolverSettings.compact_radius must exceed 1 (in units of spacing)");
  require(st.density > 0, "SolverSettings.density must be positive");
  require(st.viscosity >= 0, "SolverSettings.viscosity must not be negative");
  require(st.position_order >= 1 && st.position_order <= 3, "SolverSettings.position_order must be 1, 2 or 3");
  require(st.cfl > 0, "SolverSettings.cfl must be positive");
  require(!st.fixed_time_step || st.time_step > 0, "SolverSettings.time_step must be positive with fixed_time_step");
  require(st.pbd_radius > 1.0, "SolverSettings.pbd_radius must exceed 1 (in units of spacing)");
  require(!st.sound_speed || (*st.sound_speed >= 0 && std::isfinite(*st.sound_speed)),
          "SolverSettings.sound_speed must be >= 0 (m/s; 0 for incompressible)");
  require(!st.density_source || (*st.density_source >= 0 && std::isfinite(*st.density_source)),
          "SolverSettings.density_source must be >= 0");
  require(!st.density_correction || (*st.density_correction >= 0 && *st.density_correction <= 1),
          "SolverSettings.density_correction must lie in [0, 1] (the fraction of the density error taken out per step)");
  require(st.density_correction_tolerance > 0 && st.density_correction_tolerance < 1,
          "SolverSettings.density_correction_tolerance must lie in (0, 1)");
  require(walls_.size() == patches_.size(), "one wall condition per solid patch");
  require(!points.empty(), "no fluid points: check fluid.flood_points and the patches");
  for (const auto& p : patches_) require(p.type() == PatchType::solid, "patch '" + p.name() + "' is not solid");

  // The settings left unset take the values their comments in solver_settings.hpp give.
  if (!st.positive_stencil)
    st.positive_stencil = st.detect_free_surface ? PositiveStencil::none : PositiveStencil::all;
  if (!st.density_correction) st.density_correction = st.detect_free_surface ? 1.0 : 0.0;
  if (!st.density_source) st.density_source = !st.detect_free_surface ? 0.05 : *st.density_correction > 0 ? 0.0 : 0.01;
  if (!st.sound_speed) st.sound_speed = gravity_wave_sound_speed<Dim, Real>(points, st.gravity);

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
    const bool open = walls_[static_cast<std::size_t>(&patch - patches_.data())].crossable();
    if (pos + neg == 0 && open && n_fluid_ > 0) {
      // an open boundary no fluid is near yet (the far end of a dry bed): the fluid is on its
      // negative side, as the closest fluid point at any distance says
      std::vector<ClosestPoint<Dim, Real>> all(static_cast<std::size_t>(n_fluid_));
      closest_points(patch, Span<const VecT>{cloud_.position.data(), n_fluid_},
                     Span<ClosestPoint<Dim, Real>>{all.data(), n_fluid_});
      std::size_t best = 0;
      for (std::size_t i = 1; i < all.size(); ++i)
        if (all[i].distance < all[best].distance) best = i;
      if (all[best].signed_distance > 0) patch.flip();
    }
    if (pos + neg == 0 && patch.closed() && n_fluid_ > 0) {
      // no fluid near it (a body above the water): a closed patch holding the fluid is a tank,
      // whose normals point outwards; any other is a body, whose normals point into it
      VecT lo = patch.vertices()[0], hi = lo;
      for (const auto& v : patch.vertices()) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      const VecT far = patch.transform().to_world(hi + (hi - lo) + VecT::Ones());
      const bool outward = closest_point(patch, far).signed_distance > 0;
      if (outward != inside(patch, cloud_.position[0])) patch.flip();
    }
  }
  rest_density_ = pbd_rest_density<Dim, Real>(delta_, Real(st.pbd_radius) * delta_);
  wall_weight_ = pbd_wall_weight<Dim, Real>(delta_, Real(st.pbd_radius) * delta_);
  density_.assign(static_cast<std::size_t>(n_fluid_), rest_density_);
  free_surface_.assign(static_cast<std::size_t>(n_fluid_), 0);
  free_surface_normal_.assign(static_cast<std::size_t>(n_fluid_), VecT::Zero());
}

template <int Dim, class Real, class B>
FluidSolver<Dim, Real, B>::~FluidSolver() {}  // out of line: StepState holds a BackendOperators, complete here

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::set_fluid_velocity(const std::vector<VecT>& u) {
  if (static_cast<Index>(u.size()) != n_fluid_)
    throw std::invalid_argument("set_fluid_velocity: expected " + std::to_string(n_fluid_) + " velocities (one per fluid point), got " +
                                std::to_string(u.size()));
  for (Index i = 0; i < n_fluid_; ++i) cloud_.velocity[i] = u[i];
  velocity_previous_.assign(u.begin(), u.end());
}


template <int Dim, class Real, class B>
StepReport FluidSolver<Dim, Real, B>::step(double max_dt) {
  detail::PhaseTimer timer{phase_times_};
  StepReport rep;
  sort_points();
  generate_boundary_points();  // steps 1-4
  timer.lap(Phase::boundary_points);
  build_operators();  // step 5
  timer.lap(Phase::neighbours);
  detect_free_surface(*state_.operators);  // steps 6-7
  timer.lap(Phase::free_surface);
  Real dt = choose_time_step(state_.operators->neighbours_view(), rep.dt_limit);
  if (double(dt) > max_dt) {
    dt = Real(max_dt);
    rep.dt_limit = "end";
  }
  if (!bodies_.empty()) {
    timer.lap(Phase::pressure_setup);
    prescribe_wall_motion(dt);  // the moving walls' g and dg/dt at t + dt
    timer.lap(Phase::bodies);
  }
  if (!inlets_.empty()) {
    timer.lap(Phase::pressure_setup);
    prescribe_inflow(dt);  // step 2 of §4.1: the inlet points' far-field velocity and acceleration at t + dt
    timer.lap(Phase::inflow);
  }
  viscous_term();  // step 8
  pressure_sources(dt);  // step 9
  if (!relaxation_zones_.empty()) relax_sources();
  pressure_boundary_conditions();
  assemble_pressure_equation(dt, rep);
  timer.lap(Phase::pressure_setup);
  solve_pressure(rep);  // step 10
  timer.lap(Phase::krylov);
  if (!bodies_.empty()) {
    integrate_body_loads();
    correct_free_bodies(dt);
    timer.lap(Phase::bodies);
  }
  momentum(dt);  // steps 11-12
  if (!momentum_sources_.empty()) apply_momentum_sources(dt);  // appendix I: the internal wavemaker
  if (!relaxation_zones_.empty()) relax_velocity(dt);
  timer.lap(Phase::momentum);
  advect(dt);  // step 13
  timer.lap(Phase::advection);
  if (!bodies_.empty()) {
    move_bodies();  // the walls to t + dt, before the volume conservation and the wall constraint
    timer.lap(Phase::bodies);
  }
  conserve_volume(dt);  // step 14
  enforce_walls(state_.position_start);  // the boundary points stay in the cloud until the next step, for output
  rep.removed = static_cast<int>(remove_outside());  // step 15
  timer.lap(Phase::pbd);
  if (!inlets_.empty()) {
    rep.created = static_cast<int>(create_inflow_points(dt));  // §3.9.2: the points that entered
    timer.lap(Phase::inflow);
  }
  if (std::any_of(relaxation_zones_.begin(), relaxation_zones_.end(), [](const auto& z) { return z.elevation; })) {
    Index taken = 0;
    rep.created += static_cast<int>(relax_elevation(dt, taken));  // §3.9.4 on the elevation, by mass
    rep.removed += static_cast<int>(taken);
    timer.lap(Phase::inflow);
  }
  finish_step(dt, rep);
  return rep;
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::finish_step(Real dt, StepReport& rep) {
  const Index nf = n_fluid_;
  const Index boundary = cloud_.size() - nf;
  time_ += double(dt);
  dt_previous_ = double(dt);
  ++steps_;

  rep.time = time_;
  rep.dt = double(dt);
  rep.fluid_points = static_cast<int>(n_fluid_);
  rep.boundary_points = static_cast<int>(boundary);
  rep.free_surface_points = 0;
  for (auto f : free_surface_) rep.free_surface_points += f;
  rep.volume = fluid_volume();
  rep.kinetic_energy = kinetic_energy();
  for (Index i = 0; i < n_fluid_; ++i) rep.max_speed = std::max(rep.max_speed, double(cloud_.velocity[i].norm()));
  for (Index i = 0; i < nf; ++i)
    if (!free_surface_.empty() && i < static_cast<Index>(free_surface_.size()) && !free_surface_[i])
      rep.max_divergence = std::max(rep.max_divergence, std::abs(double(state_.divergence[i])));
}

template <int Dim, class Real, class B>
double FluidSolver<Dim, Real, B>::fluid_volume() const {
  const double cell = std::pow(double(delta_), Dim);
  double v = 0;
  for (Index i = 0; i < n_fluid_; ++i) {
    const bool fs = i < static_cast<Index>(free_surface_.size()) && free_surface_[i];
    const double r = i < static_cast<Index>(density_.size()) ? double(density_[i]) : double(rest_density_);
    v += fs || !(r > 0) ? cell : cell * double(rest_density_) / r;
  }
  return v;
}

template <int Dim, class Real, class B>
double FluidSolver<Dim, Real, B>::kinetic_energy() const {
  const double cell = std::pow(double(delta_), Dim);
  double e = 0;
  for (Index i = 0; i < n_fluid_; ++i) e += 0.5 * settings_.density * cell * double(cloud_.velocity[i].squaredNorm());
  return e;
}

// Member by member (not `template class`): each phase file instantiates its own members, and a
// translation unit that includes them all (cpp/cuda/fluid_solver_cuda.cu) must not see a member twice.
#define GW_INSTANTIATE(D, R)                                                                                    \
  template FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::FluidSolver(                                           \
      SolverSettings, std::vector<Patch<D, R>>, std::vector<WallCondition<D, R>>, std::vector<Vec<D, R>>, Vec<D, R>); \
  template FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::~FluidSolver();                                        \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::set_fluid_velocity(const std::vector<Vec<D, R>>&); \
  template StepReport FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::step(double);                               \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::finish_step(R, StepReport&);                      \
  template double FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::fluid_volume() const;                           \
  template double FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::kinetic_energy() const;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
