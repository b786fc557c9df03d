// Parameters of the flow solver (thesis chapter 3), with their defaults: this struct is the one
// place the numerical defaults live (the Python case layer reads them from the bound
// greenwater._core.SolverSettings). Lengths "in units of spacing" are multiplied by Delta.
// Settings marked "unset: ..." are resolved by the FluidSolver constructor from the initial state.
#pragma once

#include <array>
#include <limits>
#include <optional>

#include "greenwater/krylov/method.hpp"
#include "greenwater/poisson.hpp"

namespace gw {

/// Velocity update of table 3.1.
enum class VelocityScheme : int { bdf1 = 1, bdf2 = 2, bdfa = 3 };

/// What the PBD correction dx (§3.8.3) does to a point's velocity.
/// keep: nothing (the correction moves points, not momentum); take_back: a correction against the
/// motion removes that velocity, down to rest (biased: it drags the flow, measured in
/// docs/decisions/001-pbd-velocity-density-source-and-step.md); projection: u += dx / dt, as position-based fluids.
enum class PbdVelocity { keep = 0, take_back = 1, projection = 2 };

/// Preconditioner of the pressure solve (§4.2.4).
/// automatic: amg for systems with a Dirichlet point of at least 1k rows in 2D and 50k in 3D,
/// jacobi otherwise (measured, docs/decisions/010-amg-preconditioner.md: 2D x1.68 at 20k and
/// x2.48 at 80k points; 3D x0.94 at 14k, x1.1 at 64k, x1.7 at 216k; and with c_S = 20 sqrt(g H),
/// 2D x1.23 at 5k, docs/decisions/025-sound-speed-mach-0.1.md; 2D from 1k rows,
/// docs/decisions/036-cached-pair-weights-and-a-cheaper-amg-set-up.md);
/// jacobi: the diagonal (appendix D, the thesis's); amg: one aggregation-AMG V-cycle
/// (krylov/amg.hpp), rebuilt every step; none.
enum class Preconditioner { automatic = 0, jacobi, amg, none };

struct SolverSettings {
  // ---- fluid and discretisation ----
  double spacing = 0;               // Delta
  double compact_radius = 2.4;      // h / Delta (appendix J default)
  double density = 1000;            // rho
  double viscosity = 1e-6;          // nu, kinematic
  std::array<double, 3> gravity{0, -9.81, 0};

  // ---- integration (§3.7.1, §3.8.1) ----
  // BDF1 with (3.87) is symplectic Euler: neutral for the free surface's oscillations, where BDF2
  // or (3.88) with the pressure of the step's start amplify them by ~(omega dt)^2 / 2 per step
  // and still water erupts after a few seconds (docs/decisions/020-symplectic-time-integration.md)
  VelocityScheme velocity_scheme = VelocityScheme::bdf1;
  int position_order = 1;           // 1: (3.87), 2: (3.88), 3: jerk-corrected (3.89)

  // ---- time step (§3.7.2, §3.8.4) ----
  bool fixed_time_step = false;
  double time_step = 0;             // the fixed step, s
  double cfl = 1.8;                 // eps_c of (3.86)
  // Delta_min / Delta of (3.100); 0 turns the pair bound off. Without it a 2D dam break takes 119
  // steps instead of 397 with the same front, but an impact is resolved too coarsely in time (the
  // Lobovsky 2D pressure rise 15-45 ms late at 10 mm; docs/decisions/001-pbd-velocity-density-source-and-step.md).
  double min_distance = 0.4;
  // (3.100) also between a fluid point and the boundary points (its own projection included).
  // Off: a point's approach to a wall is stopped by the wall clearance (enforce_walls), not by the
  // step, and at an impact the step collapsed to the time to cover the last (clearance -
  // Delta_min). Measured (Lobovsky 2D, 5 mm, 2 x 10 runs): off,
  // impact noise 193 / 199 Pa against 259 / 396, the same impulse, 10-14 % fewer steps.
  bool time_step_wall_pairs = false;
  double viscous_safety = 0.25;     // dt <= viscous_safety (1/2)^d Delta^2 / nu (explicit viscosity)
  double max_time_step = std::numeric_limits<double>::infinity();
  double initial_time_step = 0;     // 0: from the acceleration bound
  double max_growth = 1.25;         // dt_{n+1} <= max_growth dt_n (keeps BDF2's step ratio r_t bounded)

  // ---- pressure equation (§3.6, §4.2.4) ----
  krylov::Method solver = krylov::Method::qmrcgstab;
  int max_iterations = 700;
  double max_error = 1e-6;          // relative residual
  Preconditioner preconditioner = Preconditioner::automatic;
  double diagonal_shift = 1e-8;     // eps_ii of §3.6.2
  double lambda_laplacian = 1.0;    // lambda_L of (3.59)
  // The wall's Neumann rows (poisson.hpp): taylor (3.59) takes u_nn = lap(u) at the parent,
  // second_order adds the tangential curvature from a quadratic fit there. The sum Laplacian's row
  // at the parent is the limit next to a wall, so second_order does not raise the solver's order
  // (docs/decisions/023-second-order-wall-rows.md).
  NeumannForm wall_neumann = NeumannForm::taylor;
  // pressure force (3.10) only along directions the stencil resolves: moment eigenvalues below
  // this fraction of the largest give no force (momentum.cpp); 0: off
  double gradient_resolution = 1e-2;
  // §3.6.2 clamp on which rows (poisson.hpp). Unset: all for a confined flow (the 50^2 cavity's
  // v profile 0.068 rms off Ghia against 0.087), none with a free surface (the clamp breaks the
  // rows' exactness for linear fields next to walls: hydrostatic pressure 1.8 % (2D) / 5.5 % (3D)
  // off in still water).
  std::optional<PositiveStencil> positive_stencil;

  // ---- divergence damping (3.70), (3.75) ----
  double lambda_c = 1.0;            // multiplier of the neighbourhood's largest relative speed
  double c_min = 0.3;               // m/s, floor of the damping speed
  double lambda_b = 0.25;           // boundary feedback of (3.75): the error e_{n+1} = -lambda_b e_n (pressure_boundary.cpp)
  // Pressure propagation speed c_S (m/s, (3.69)) of the quasi-compressible interior rows
  // lap p - (p - p_n) / (c_S dt)^2 = rho lambda_F div u (pressure_equation.cpp); 0: incompressible.
  // Unset: 20 sqrt(g H), H the initial fluid's extent along gravity (0 without gravity): sqrt(g H)
  // is the speed scale a column of height H reaches (a dam-break front runs at ~2 sqrt(g H)).
  // c_S = 20 sqrt(g H) keeps the Mach number near 0.1: the 2D dam break's front is then the
  // incompressible one (0.007 a off the converged front at 5 000 points with kappa 0.02 as with
  // c_S = 0; 6 sqrt(g H): 0.028), and the Lobovsky impact noise stays below the incompressible rows'
  // (docs/decisions/025-sound-speed-mach-0.1.md, 012-quasi-compressible-pressure-rows.md).
  std::optional<double> sound_speed;
  // kappa of the density-error source (pressure_sources.cpp); 0: off. Unset: 0.05 for a confined
  // flow, 0 with a free surface (0.01 there if density_correction is 0). The source leaves behind
  // a velocity of ~kappa e / dt per step, so its effect grows as the step shrinks: at 20 000
  // points the dam-break front ran 0.056 / 0.042 / 0.025 a off the converged one with kappa
  // 0.02 / 0.015 / 0.01 (docs/decisions/025-sound-speed-mach-0.1.md; 001-pbd-velocity-density-source-and-step.md:
  // without a density correction the PBD leaves a falling column compressed by 4-5 %; 0.05 stirs the 3D still-water
  // tank; the confined cavity collapses without it and is closest to Ghia's profiles at 0.05).
  std::optional<double> density_source;
  // Fraction of the density error taken out per step by a position-only correction: the
  // displacement -grad phi with (lap - 1/(c_S dt)^2) phi = density_correction (1 - rho_i/rho_rest)
  // on the pressure equation's operator, homogeneous conditions (phi = 0 at the free surface, no
  // flux through walls), so div(dx) = -density_correction e; rho_i the Wendland sum over h, rows
  // only where no wall or free-surface point is within h (pressure_sources.cpp, advection.cpp).
  // Unlike the density source it moves points and leaves the velocity alone. Unset: 1 with a free
  // surface, 0 for a confined flow. Measured on the 2D dam break against the converged front
  // (docs/decisions/026-position-only-density-correction.md): with 1 (and no density source)
  // 0.049 / 0.0135 / 0.0101 a at 1 250 / 5 000 / 20 000 points, against 0.048 / 0.019 / 0.022
  // with the density source 0.01.
  std::optional<double> density_correction;
  double density_correction_tolerance = 1e-2;  // relative residual of its Krylov solve
  double wall_damping_layers = 1.0;  // no (3.65) source within this many Delta of a wall (pressure_sources.cpp)

  // ---- free surface (§3.5) ----
  bool detect_free_surface = true;      // false: a confined flow (all-Neumann pressure equation, §5.2)
  double free_surface_threshold = 0.5;  // lambda_FS of (3.47)
  double scan_radius = 0.8;             // R / Delta of the scan sphere (§3.5.2)
  // Where p = p_air holds, in units of Delta beyond the free-surface points along their normal:
  // each point stands for a cell, so the surface lies Delta/2 beyond the outermost points; the
  // Dirichlet value is the hydrostatic extrapolation p_i = rho s Delta max(0, n.(a_i - f)) (0: p_i = 0).
  double free_surface_offset = 0.5;

  // ---- boundary points (§3.4.2) ----
  double projection_distance = 1.0;     // fluid points closer than this (x Delta) to a wall are projected
  double merge_distance = 0.3;          // boundary points closer than this (x Delta) to an earlier one are dropped
  // fluid points are kept this far (x Delta) on the fluid side of walls: just inside the first
  // layer of the flood fill (0.5 Delta) and outside its touching band (1.01 x, boundary_points.cpp),
  // so a layer resting there keeps its velocity. Measured: 0.4 let points press into the wall
  // (Lobovsky 2D, 5 mm, 5 runs: median impact noise 619 Pa; 251 Pa at 0.48); 0.499 made the resting
  // layer 'touching' and stalled the cavity (20^2 rms 0.75 against 0.11) (docs/decisions/003-wall-clearance-and-wall-constraint.md)
  double wall_clearance = 0.48;

  // ---- position-based volume conservation (§3.8.3) ----
  int pbd_iterations = 7;
  double pbd_radius = 2.0;          // h_P / Delta (decision 032)
  double pbd_min_pair = 0.6;        // fluid pairs closer than this (units of Delta) pushed apart; 0: none (decision 032)
  double compression = 1.0;
  double pbd_relaxation = 1e-5;     // eps_P of (3.96), in units of 1/Delta^2
  PbdVelocity pbd_velocity = PbdVelocity::keep;  // what the correction does to the velocity (volume_conservation.cpp)
  bool pbd_two_sided = false;       // points with no free surface within h: expansion corrected too

  // ---- domain: points outside [lo, hi] are removed (step 15 of §4.1) ----
  bool has_domain = false;
  std::array<double, 3> domain_lo{}, domain_hi{};
};

}  // namespace gw
