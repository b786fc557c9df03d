// The incompressible free-surface solver: the time step of thesis §4.1 with each of its
// sub-steps (boundary points §3.4.2, free surface §3.5, pressure equation §3.6, momentum §3.7,
// Lagrangian advection and position-based volume conservation §3.8, adaptive time step §3.8.4).
//
// Fluid points persist between steps; boundary points are regenerated every step and appended
// after them (indices n_fluid .. n_fluid + n_boundary - 1), so one Operators object serves the
// whole cloud. Each sub-step is timed (phase_times()).
//
// The backend is a type, B (OpenMP by default; the CUDA instantiation is compiled by
// cpp/cuda/fluid_solver_cuda.cu): every phase launches its kernels with parallel_for(B{}, ...),
// and the pressure operator, the Krylov methods and the AMG run on the same B.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "greenwater/geometry.hpp"
#include "greenwater/operators.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/point_cloud.hpp"
#include "greenwater/poisson.hpp"
#include "greenwater/solver/body_motion.hpp"
#include "greenwater/solver/inlet.hpp"
#include "greenwater/solver/momentum_source.hpp"
#include "greenwater/solver/relaxation_zone.hpp"
#include "greenwater/solver/solver_settings.hpp"

namespace gw {

template <class B, int Dim, class Real>
class BackendOperators;  // greenwater/operators_impl.hpp
template <int Dim>
struct FreeBodyProperties;  // greenwater/solver/free_body.hpp

/// Wall condition of a solid patch (thesis table 2.1).
template <int Dim, class Real>
struct WallCondition {
  bool free_slip = false;
  // An open boundary (§3.9.3) instead of a wall: its boundary points carry their parent's velocity
  // and acceleration (the velocity constant across it; the pressure's Neumann row (3.75) then
  // reads n.grad p = rho n.(f - nu curl curl u - a), (2.30)), fluid points cross it freely and are
  // removed once behind it. Points are not created there: fluid that enters leaves a gap.
  bool open = false;
  // An inlet (§3.9.2, inlet.hpp): crossed like an open boundary, its boundary points carry the far
  // field's velocity and acceleration, and fluid points enter through it (add_inlet gives the field).
  bool inlet = false;
  bool crossable() const { return open || inlet; }
  Vec<Dim, Real> surface_velocity = Vec<Dim, Real>::Zero();  // tangential velocity of a fixed wall (a lid)
};

/// A rigid body's state for output: its motion now and the fluid's load in the last step.
template <int Dim>
struct BodyState {
  std::string name;
  std::vector<Index> patches;  // indices into the solver's solid patches
  BodyMotion<Dim, double> motion;
  BodyLoads<Dim> loads;
};

/// What one step did, for the log.
struct StepReport {
  double time = 0, dt = 0;
  int fluid_points = 0, boundary_points = 0, free_surface_points = 0;
  int iterations = 0;
  int density_iterations = 0;  // Krylov iterations of the position-only density correction (0: off)
  double residual = 0;
  std::string solver_status;
  bool singular = false;  // no Dirichlet point anywhere: the all-Neumann problem of §5.2
  int removed = 0;        // points removed this step (left the domain, non-finite, or taken by the elevation relaxation)
  int created = 0;        // fluid points the inlets and the elevation relaxation made this step
  double volume = 0;      // fluid volume (see FluidSolver::fluid_volume)
  double kinetic_energy = 0;
  double max_speed = 0;
  double max_divergence = 0;
  std::string dt_limit;   // which bound set the step: cfl, pairs, pair_floor, viscous, acceleration, growth, max, initial, fixed, end
};

/// Phases of the step, in order.
enum class Phase : int {
  boundary_points = 0, neighbours, free_surface, pressure_setup, krylov, momentum, advection, pbd, bodies, inflow, count
};
const char* phase_name(Phase p);

/// What the phases of one step hand each other (thesis §4.1), rebuilt every step: the operators
/// on this step's cloud, the viscous term, the pressure equation and its solution's
/// gradient. Indices run over the whole cloud (fluid points, then boundary points) unless noted.
template <int Dim, class Real, class B = backend::OpenMP>
struct StepState {
  using VecT = Vec<Dim, Real>;
  LaplacianWeighting weighting;
  std::unique_ptr<BackendOperators<B, Dim, Real>> operators;
  std::vector<VecT> viscous;                     // lap u of (3.36), capped where nearly degenerate
  std::vector<Real> divergence;                  // div u (3.23)
  std::vector<VecT> divergence_gradient;         // grad div u, for curl curl u (2.23) at walls
  PoissonBoundary<Dim, Real> boundary;           // each row's condition
  std::vector<Real> values;                      // each row's source, Dirichlet or Neumann value
  PoissonCoefficients<Dim, Real> coefficients;   // the quasi-compressible reaction term
  std::unique_ptr<PoissonOperator<Dim, Real, B>> poisson;
  std::vector<Real> rhs;
  std::vector<Real> density_values, density_rhs;  // the position-only density correction's rows
  std::vector<Real> density_potential;            // its phi: the points move by -grad phi
  std::vector<VecT> velocity_start, acceleration_start, position_start;  // fluid points, u_n, a_n, x_n
};

template <int Dim, class Real, class B = backend::OpenMP>
class FluidSolver {
 public:
  using VecT = Vec<Dim, Real>;

  /// `patches`: the solid patches (free-surface patches only bound the initial fill and are not
  /// passed); each is oriented here so that its normals point out of the fluid. `points`: the
  /// initial fluid points (from the flood fill). Throws std::invalid_argument naming the setting.
  FluidSolver(SolverSettings settings, std::vector<Patch<Dim, Real>> patches,
              std::vector<WallCondition<Dim, Real>> walls, std::vector<VecT> points, VecT initial_velocity);
  ~FluidSolver();

  /// Advances one time step (adaptive or fixed); returns what it did.
  StepReport step(double max_dt = std::numeric_limits<double>::infinity());
  /// Advances with steps that end exactly at `time` (the last step shortened) or at the first
  /// step beyond it when the fixed step does not divide the interval.
  double time() const { return time_; }
  Index steps() const { return steps_; }
  const SolverSettings& settings() const { return settings_; }

  // ---- state (fluid points first, then this step's boundary points) ----
  /// Fluid and boundary points of the last step.
  const PointCloud<Dim, Real>& cloud() const { return cloud_; }
  Index fluid_size() const { return n_fluid_; }
  /// Replaces the fluid points' velocities (one per fluid point, in the cloud's current order):
  /// an initial field, or a coupling that imposes one. The history (BDF2) restarts from it.
  void set_fluid_velocity(const std::vector<VecT>& u);
  /// Before the first step: `steps` steps of settling under gravity, the fluid's velocity taken
  /// away after each and the bodies held at rest; then the clock is put back (time(), steps() as
  /// before), every fluid point gets `velocity` and the bodies their t = 0 state (settling.cpp).
  void settle(int steps, const VecT& velocity);
  Index total_removed() const { return removed_total_; }
  /// Fluid points the inlets have made since the start.
  Index total_created() const;
  /// Sum over fluid points of Delta^d rho_rest / rho_i (PBD density), free-surface points counted
  /// as Delta^d: the volume the points represent.
  double fluid_volume() const;
  double kinetic_energy() const;

  /// Pressure interpolated (Shepard, (3.4)) at `at` from fluid and boundary points within h;
  /// 0 (the air pressure) where no point is within h.
  std::vector<Real> sample_pressure(const std::vector<VecT>& at) const;
  /// Free-surface elevation on vertical lines through `at`: the highest fluid point within Delta
  /// of the line, plus Delta/2 (each point stands for a cell of size Delta); NaN where no fluid.
  std::vector<Real> wave_elevation(const std::vector<VecT>& at) const;

  /// The state the next step reads, as bytes (checkpoint.cpp), and back: a solver built from the
  /// same settings, patches and initial points that loads the bytes continues bit for bit.
  /// load_state throws std::invalid_argument for bytes of another dimension, precision or format.
  std::string save_state() const;
  void load_state(const std::string& bytes);

  // ---- moving bodies (bodies.cpp, thesis §2.8) ----
  /// Makes the solid patches `patches` (indices into the constructor's list) one rigid body moved
  /// by `law` (its BodyMotion at any time; the patches' coordinates are its placement at t = 0,
  /// so law(0).pose is normally the identity). The patches are placed at law(time()) at once.
  /// Returns the body's index. Throws std::invalid_argument for a patch that is unknown or
  /// already in a body.
  Index add_body(std::string name, std::vector<Index> patches, MotionLaw<Dim> law);
  /// Makes the solid patches one free rigid body (free_body.hpp): moved by the fluid's load, its
  /// weight (the solver's gravity) and contact with the fixed walls, from its centre of gravity
  /// properties.centre0 at rest orientation with the initial velocity and angular velocity given.
  Index add_free_body(std::string name, std::vector<Index> patches, const FreeBodyProperties<Dim>& properties,
                      const Vec<Dim, double>& velocity, const Curl<Dim, double>& angular_velocity);
  Index body_count() const { return static_cast<Index>(bodies_.size()); }
  /// The body's motion at time() and the fluid's load on it in the last step.
  BodyState<Dim> body_state(Index body) const;
  /// Replaces the body force per unit mass f (gravity) from the next step on: a tank solved in its
  /// own frame takes f = g - a_frame (the inertial force of its rigid motion).
  void set_gravity(const VecT& g) {
    gravity_ = g;
    for (int a = 0; a < Dim; ++a) settings_.gravity[a] = double(g[a]);
  }
  /// Replaces a body's law (a coupling that drives it from outside); takes effect at the next step.
  void set_body_law(Index body, MotionLaw<Dim> law);

  // ---- relaxation zones (relaxation.cpp, thesis §3.9.4) ----
  /// Adds a zone; from the next step on its fluid points' velocity (after the momentum step) and
  /// optionally their pressure source are blended with its target by (3.101). Returns its index;
  /// throws std::invalid_argument for an empty box, an axis out of range or beta <= 0.
  Index add_relaxation_zone(RelaxationZone<Dim> zone);
  const std::vector<RelaxationZone<Dim>>& relaxation_zones() const { return relaxation_zones_; }

  // ---- inlets (inflow.cpp, thesis §3.9.2, inlet.hpp) ----
  /// Feeds the inlet patch `patch` (a planar patch whose WallCondition has `inlet`) from `field`
  /// (null: still water), evaluated at the case point minus `origin`; lays its lanes in phase with
  /// the fluid points next to it. Returns the inlet's index; throws std::invalid_argument for a
  /// patch that is not an inlet, already fed, moving or not planar.
  Index add_inlet(Index patch, std::shared_ptr<const waves::WaveField> field, const Vec<Dim, double>& origin);
  const std::vector<Inlet<Dim>>& inlets() const { return inlets_; }

  // ---- internal wavemakers (momentum_source.cpp, thesis appendix I) ----
  /// Adds Choi & Yoon's momentum source; from the next step on the fluid points within its width
  /// get its acceleration. Throws std::invalid_argument for a width <= 0, a direction that is not
  /// a horizontal unit vector, or components of unequal counts or omega <= 0.
  Index add_momentum_source(MomentumSource<Dim> source);

  /// Accumulated wall seconds per phase since construction.
  const std::array<double, static_cast<int>(Phase::count)>& phase_times() const { return phase_times_; }

  /// The weight of a wall point in the PBD density (see position_based_dynamics): calibrated so
  /// that a lattice whose first layer sits Delta/2 from a flat wall is at rest density.
  Real wall_weight() const { return wall_weight_; }
  Real rest_density() const { return rest_density_; }

 private:
  // The phases of step(), in order; each has its own file under cpp/src/solver/.
  void sort_points();                                   // point_order.cpp
  void generate_boundary_points();                      // boundary_points.cpp, steps 1-4
  void build_operators();                               // neighbours.cpp, step 5
  void detect_free_surface(BackendOperators<B, Dim, Real>& ops);  // free_surface.cpp, steps 6-7
  Real choose_time_step(NeighbourView nbrs, std::string& limit) const;  // time_step.cpp
  void viscous_term();                                  // viscous_term.cpp, step 8
  void pressure_sources(Real dt);                       // pressure_sources.cpp, step 9
  void pressure_boundary_conditions();                  // pressure_boundary.cpp, step 9
  void assemble_pressure_equation(Real dt, StepReport& rep);  // pressure_equation.cpp, step 9
  void solve_pressure(StepReport& rep);                 // pressure_solve.cpp, step 10
  void momentum(Real dt);                               // momentum.cpp, steps 11-12
  void relax_velocity(Real dt);                         // relaxation.cpp: (3.101) on u_{n+1}
  void apply_momentum_sources(Real dt);                 // momentum_source.cpp: appendix I's source on u_{n+1}
  void relax_sources();                                 // relaxation.cpp: (3.101) on the pressure source, b_target = 0
  Index relax_elevation(Real dt, Index& removed);       // relaxation.cpp: (3.101) on the elevation, by points made and removed
  void advect(Real dt);                                 // advection.cpp, step 13
  void conserve_volume(Real dt);                        // volume_conservation.cpp, step 14
  void enforce_walls(const std::vector<VecT>& displacement_reference);  // boundary_points.cpp
  Index remove_outside();                               // cleanup.cpp, step 15
  void prescribe_inflow(Real dt);                       // inflow.cpp: the inlet points' u, du/dt at t + dt
  Index create_inflow_points(Real dt);                  // inflow.cpp: fluid points entering through the inlets
  Index append_fluid_points(const std::vector<VecT>& x, const std::vector<VecT>& u, const std::vector<VecT>& a,
                            const std::vector<Real>& p, std::uint8_t surface);  // inflow.cpp: new points after the fluid ones
  std::vector<VecT> inflow_beyond(Real dt) const;       // inflow.cpp: the far field's fluid behind the inlets, for the PBD density
  void prescribe_wall_motion(Real dt);                  // bodies.cpp: the walls' g, dg/dt at t + dt
  void integrate_body_loads();                          // bodies.cpp: force and moment on each body
  void correct_free_bodies(Real dt);                    // bodies.cpp: free bodies to t + dt with this step's load
  void integrate_surface_loads();                       // bodies.cpp: the same over the real geometry
  void move_bodies();                                   // bodies.cpp: the patches to their t + dt placement
  void place_bodies(double t);                          // bodies.cpp: every body at law(t)
  void finish_step(Real dt, StepReport& rep);           // fluid_solver.cpp
  template <class Archive>
  void state_records(Archive& a);                       // checkpoint.cpp: what save/load_state store

  SolverSettings settings_;
  std::vector<Patch<Dim, Real>> patches_;
  std::vector<WallCondition<Dim, Real>> walls_;
  PointCloud<Dim, Real> cloud_;   // fluid points [0, n_fluid_), boundary points after
  Index n_fluid_ = 0;
  std::vector<VecT> velocity_previous_;  // u_{n-1} of the fluid points
  std::vector<std::uint8_t> free_surface_;
  std::vector<VecT> free_surface_normal_;  // n_i = -B_i o_i / |B_i o_i| of free-surface points
  double time_ = 0, dt_previous_ = 0;
  Index steps_ = 0, removed_total_ = 0;
  Real delta_, h_, rest_density_ = 1, wall_weight_ = 1;
  VecT gravity_;
  std::vector<Real> density_;  // PBD density of the fluid points after the last step
  std::array<double, static_cast<int>(Phase::count)> phase_times_{};
  StepState<Dim, Real, B> state_;

  struct Body {
    std::string name;
    std::vector<Index> patches;
    MotionLaw<Dim> law;
    BodyMotion<Dim, double> now, next;  // at time_ and at the end of the step being taken
    BodyLoads<Dim> loads;
    std::shared_ptr<const FreeBodyProperties<Dim>> free;  // null: a prescribed body (law)
  };
  Index claim_patches(const std::string& name, const std::vector<Index>& patches);  // bodies.cpp
  void contact_fixed_walls(Body& body);                     // bodies.cpp: a free body against the fixed walls
  std::vector<double> free_body_records() const;            // checkpoint.cpp: the free bodies' state
  void set_free_body_records(const std::vector<double>& r);
  std::vector<Body> bodies_;
  std::vector<RelaxationZone<Dim>> relaxation_zones_;
  std::vector<Inlet<Dim>> inlets_;
  std::vector<MomentumSource<Dim>> momentum_sources_;
  std::vector<Index> body_of_patch_;                       // -1: a fixed patch
  std::vector<BodyMotion<Dim, Real>> wall_motion_;          // per patch: the motion its boundary points get
  std::vector<RigidTransform<Dim, Real>> previous_pose_;    // per patch: its transform at the step's start
  std::vector<RigidTransform<Dim, Real>> placement_;        // per patch: its transform in the case (t = 0, at rest)
};

}  // namespace gw
