// The flow solver's sub-steps on exact configurations (thesis §3.5, §3.8.3, §4.1).
#include <gtest/gtest.h>

#include <cmath>

#include "greenwater/flood_fill.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/solver/position_based_dynamics.hpp"
#include "greenwater/solver/prescribed_motion.hpp"
#include "greenwater/waves/wave_field.hpp"

namespace gw {
namespace {

using V2 = Vec<2, double>;

/// nx x ny lattice of spacing d, first layer d/2 above y = 0.
std::vector<V2> lattice(int nx, int ny, double d) {
  std::vector<V2> x;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) x.push_back(V2((i + 0.5) * d, (j + 0.5) * d));
  return x;
}

TEST(PositionBasedDynamics, LatticeOnAWallIsAtRest) {
  const double d = 0.1, h = 1.6 * d;
  const double rest = pbd_rest_density<2, double>(d, h);
  const double ww = pbd_wall_weight<2, double>(d, h);
  EXPECT_GT(ww, 0.0);
  EXPECT_LT(ww, 1.0);  // the wall row sits closer than the missing mirror layer would
  auto fluid = lattice(20, 8, d);
  std::vector<V2> wall;
  for (int i = -3; i < 23; ++i) wall.push_back(V2((i + 0.5) * d, 0.0));
  PbdSettings<2, double> s;
  s.radius = h;
  s.spacing = d;
  s.rest_density = rest;
  s.wall_weight = ww;
  const auto before = fluid;
  const auto rho = pbd_correct<2, double>(fluid, wall, s);
  double moved = 0;
  for (std::size_t k = 0; k < fluid.size(); ++k) moved = std::max(moved, (fluid[k] - before[k]).norm());
  EXPECT_LT(moved, 1e-4 * d);  // the calibration holds to ~1e-5 in density
  // interior points of the first layer (away from the ends) are at rest density
  EXPECT_NEAR(rho[10] / rest, 1.0, 1e-5);
  EXPECT_NEAR(rho[20 * 4 + 10] / rest, 1.0, 1e-6);
}

TEST(PositionBasedDynamics, CompressedCloudExpands) {
  const double d = 0.1, h = 1.6 * d;
  auto fluid = lattice(12, 12, 0.85 * d);
  PbdSettings<2, double> s;
  s.radius = h;
  s.spacing = d;
  s.rest_density = pbd_rest_density<2, double>(d, h);
  s.iterations = 20;
  const auto before = fluid;
  const auto rho = pbd_correct<2, double>(fluid, {}, s);
  // the centre point's density falls towards the rest density, the cloud spreads
  const double spread_before = (before.back() - before.front()).norm();
  const double spread_after = (fluid.back() - fluid.front()).norm();
  EXPECT_GT(spread_after, spread_before * 1.02);
  EXPECT_LT(rho[6 * 12 + 6] / s.rest_density, 1.25);
}

TEST(PositionBasedDynamics, FixedFluidBeyondAPlaneCompletesTheDensity) {
  // A lattice whose first column sits Delta/2 right of the plane x = 0, compressed to 0.97 Delta
  // (fluid pressed against an inlet). Alone, its first column reads a deficit (no fluid beyond
  // the plane) and the corrections of the columns behind push it across the plane. With the
  // lattice continued beyond the plane as fixed fluid (an inlet's far field) it reads the bulk's
  // density, and the fixed points push back: it moves 60 % as far towards the plane.
  const double d = 0.1, h = 2.0 * d, c = 0.97 * d;
  std::vector<V2> fluid;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 10; ++i) fluid.push_back(V2(0.5 * d + i * c, (j + 0.5) * c));
  std::vector<V2> below, beyond;  // fixed fluid under the block (both runs), and beyond the plane
  for (int j = -4; j < 0; ++j)
    for (int i = 0; i < 10; ++i) below.push_back(V2(0.5 * d + i * c, (j + 0.5) * c));
  beyond = below;
  for (int j = -4; j < 16; ++j)
    for (int i = 0; i < 3; ++i) beyond.push_back(V2(-0.5 * d - i * c, (j + 0.5) * c));
  PbdSettings<2, double> s;
  s.radius = h;
  s.spacing = d;
  s.rest_density = pbd_rest_density<2, double>(d, h);
  s.iterations = 5;
  auto first_column_shift = [&](const std::vector<V2>& x) {
    double m = 0;
    for (int j = 2; j < 10; ++j) m += x[j * 10][0] - fluid[j * 10][0];
    return m / 8;
  };
  auto run = [&](const std::vector<V2>& fixed, std::vector<V2>& x) {
    PbdSettings<2, double> sf = s;
    sf.fixed_fluid = fixed.data();
    sf.fixed_fluid_count = static_cast<Index>(fixed.size());
    return pbd_correct<2, double>(x, {}, sf);
  };
  auto alone = fluid, with = fluid;
  const auto rho_alone = run(below, alone), rho_with = run(beyond, with);
  const std::size_t first = 5 * 10, bulk = 5 * 10 + 5;  // row 5: the first column and the middle
  EXPECT_LT(rho_alone[first] / rho_alone[bulk], 0.92);        // measured 0.88
  EXPECT_NEAR(rho_with[first] / rho_with[bulk], 1.0, 0.04);  // measured 1.02
  EXPECT_LT(first_column_shift(alone), -0.1 * d);             // measured -0.148 Delta
  EXPECT_GT(first_column_shift(with), 0.75 * first_column_shift(alone));  // measured -0.089 Delta
}

TEST(PositionBasedDynamics, TwoSidedConstraintContractsAnExpandedBulk) {
  // A lattice expanded to 1.1 Delta: the clamped constraint leaves it alone, the two-sided one
  // (flagged away from the edges, as the solver flags points with no free surface near) pulls
  // the bulk together.
  const double d = 0.1, h = 1.6 * d;
  const int m = 14;
  auto fluid = lattice(m, m, 1.1 * d);
  PbdSettings<2, double> s;
  s.radius = h;
  s.spacing = d;
  s.rest_density = pbd_rest_density<2, double>(d, h);
  s.iterations = 10;
  const int a = 5 * m + 5, b = 8 * m + 8;  // two bulk points, 3 rows and 3 columns apart
  auto clamped = fluid;
  pbd_correct<2, double>(clamped, {}, s);
  EXPECT_NEAR((clamped[b] - clamped[a]).norm(), (fluid[b] - fluid[a]).norm(), 1e-12);
  std::vector<std::uint8_t> bulk(fluid.size(), 0);
  for (int j = 2; j < m - 2; ++j)
    for (int i = 2; i < m - 2; ++i) bulk[j * m + i] = 1;
  s.two_sided = bulk.data();
  auto two_sided = fluid;
  const auto rho = pbd_correct<2, double>(two_sided, {}, s);
  EXPECT_LT((two_sided[b] - two_sided[a]).norm(), 0.99 * (fluid[b] - fluid[a]).norm());  // measured 0.983
  EXPECT_GT(rho[a] / s.rest_density, 0.8);
}

TEST(PositionBasedDynamics, CloseFluidPairIsHeldApart) {
  // With the density constraint out of play (a compression of 100 is never reached) the pair
  // constraint moves each point of a pair 0.3 Delta apart by half the overlap, to exactly min_pair
  // apart along their line, and leaves a pair already farther apart where it is.
  const double d = 0.1, h = 1.6 * d;
  PbdSettings<2, double> s;
  s.radius = h;
  s.spacing = d;
  s.rest_density = pbd_rest_density<2, double>(d, h);
  s.compression = 100;
  s.iterations = 1;
  s.min_pair = 0.7 * d;
  std::vector<V2> fluid{V2(0.0, 0.0), V2(0.3 * d * 0.6, 0.3 * d * 0.8)};
  pbd_correct<2, double>(fluid, {}, s);
  EXPECT_NEAR((fluid[1] - fluid[0]).norm(), 0.7 * d, 1e-12);
  EXPECT_NEAR((fluid[0] + fluid[1]).x(), 0.3 * d * 0.6, 1e-12);  // the centre stays
  EXPECT_NEAR((fluid[1] - fluid[0]).x() / (fluid[1] - fluid[0]).norm(), 0.6, 1e-12);
  std::vector<V2> far{V2(0.0, 0.0), V2(0.8 * d, 0.0)};
  pbd_correct<2, double>(far, {}, s);
  EXPECT_NEAR((far[1] - far[0]).norm(), 0.8 * d, 1e-12);
  // wall points are not held at min_pair: a first layer sits Delta/2 from its wall row
  std::vector<V2> one{V2(0.0, 0.5 * d)};
  pbd_correct<2, double>(one, {V2(0.0, 0.0)}, s);
  EXPECT_NEAR(one[0].y(), 0.5 * d, 1e-12);
}

struct Tank {
  std::vector<Patch<2, double>> solids;
  std::vector<V2> points;
};

Tank still_tank(double d) {
  Tank t;
  t.solids.push_back(make_box<2, double>("tank", PatchType::solid, V2(0, 0), V2(1, 1)));
  std::vector<Patch<2, double>> all = t.solids;
  all.push_back(make_polyline<double>("water", PatchType::free_surface, {V2(-0.1, 0.5), V2(1.1, 0.5)}, false));
  FloodFillSettings<2, double> fs;
  fs.spacing = d;
  fs.lo = V2(-2 * d, -2 * d);
  fs.hi = V2(1 + 2 * d, 1 + 2 * d);
  fs.flood_points = {V2(0.5, 0.25)};
  t.points = flood_fill<2, double>(Span<const Patch<2, double>>{all.data(), 2}, fs).points;
  return t;
}

TEST(FluidSolver, FreeSurfaceIsTheTopLayer) {
  const double d = 0.05;
  Tank t = still_tank(d);
  ASSERT_EQ(t.points.size(), 200u);
  SolverSettings s;
  s.spacing = d;
  s.initial_time_step = 1e-6;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  const StepReport r = solver.step();
  EXPECT_EQ(r.free_surface_points, 20);
  const auto& c = solver.cloud();
  for (Index i = 0; i < solver.fluid_size(); ++i)
    EXPECT_EQ(c.kind[i] == PointKind::free_surface, c.position[i].y() > 0.45) << c.position[i].transpose();
  // 20 bottom + 2 x 10 side projections (a corner point projects onto both walls)
  EXPECT_EQ(r.boundary_points, 40);
}

TEST(FluidSolver, StillWaterStaysHydrostatic) {
  const double d = 0.05;
  Tank t = still_tank(d);
  SolverSettings s;
  s.spacing = d;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  StepReport r;
  while (solver.time() < 0.5) r = solver.step();
  const double p = solver.sample_pressure({V2(0.5, 0.1)})[0];
  EXPECT_NEAR(p / (1000 * 9.81 * 0.4), 1.0, 0.005);
  EXPECT_LT(r.max_speed, 0.01 * std::sqrt(9.81 * 0.5));
  EXPECT_EQ(solver.total_removed(), 0);
  EXPECT_NEAR(solver.fluid_volume() / 0.5, 1.0, 5e-3);
}

/// One step of a tank at rest, without gravity, whose water is squeezed to 90 % of its depth:
/// the highest point's rise and the largest speed after the step.
std::pair<double, double> squeezed_water_after_one_step(double density_correction) {
  const double d = 0.05;
  Tank t = still_tank(d);
  for (V2& x : t.points) x.y() *= 0.9;
  SolverSettings s;
  s.spacing = d;
  s.gravity = {0.0, 0.0, 0.0};
  s.pbd_iterations = 0;  // only the density correction moves points
  s.density_source = 0.0;
  s.density_correction = density_correction;
  s.density_correction_tolerance = 1e-8;
  s.fixed_time_step = true;
  s.time_step = 1e-3;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  double top = 0;
  for (const V2& x : t.points) top = std::max(top, x.y());
  const StepReport r = solver.step();
  double after = 0;
  for (Index i = 0; i < solver.fluid_size(); ++i) after = std::max(after, solver.cloud().position[i].y());
  return {after - top, r.max_speed};
}

TEST(FluidSolver, DensityCorrectionMovesPointsAndLeavesTheVelocity) {
  // Without gravity and at rest, the pressure is zero and nothing else moves the points: the
  // correction alone lifts the squeezed water towards its depth (the bulk's 10 % deficit is
  // taken out within h of the surface only through the potential), the velocity stays zero.
  const auto [rise_off, speed_off] = squeezed_water_after_one_step(0.0);
  const auto [rise, speed] = squeezed_water_after_one_step(1.0);
  EXPECT_EQ(rise_off, 0.0);
  EXPECT_EQ(speed_off, 0.0);
  EXPECT_EQ(speed, 0.0);
  EXPECT_GT(rise, 0.01);  // of the 0.05 m squeezed out
  EXPECT_LT(rise, 0.05);
}

/// The first step's pressure on the lattice at rest against rho g (H - y) at every fluid point,
/// relative to rho g H.
double hydrostatic_error(const std::string& positive_stencil) {
  const double d = 0.05;
  Tank t = still_tank(d);
  SolverSettings s;
  s.spacing = d;
  s.positive_stencil = parse_positive_stencil(positive_stencil);
  // the PBD at h_P = 1.6 Delta leaves the lattice exactly at rest; at the default 2 Delta it reads
  // the tank's corners as compressed and moves their points in the first step (5.7e-4 of rho g H)
  s.pbd_radius = 1.6;
  s.pbd_min_pair = 0;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  solver.step();
  const auto& c = solver.cloud();
  double worst = 0;
  for (Index i = 0; i < solver.fluid_size(); ++i)
    worst = std::max(worst, std::abs(c.pressure[i] - 1000 * 9.81 * (0.5 - c.position[i].y())));
  return worst / (1000 * 9.81 * 0.5);
}

TEST(FluidSolver, HydrostaticPressureIsExactWithoutThePositiveStencilClamp) {
  // Every row is exact for linear fields (the sum Laplacian, the Taylor Neumann rows, the
  // hydrostatic Dirichlet extrapolation with normals at right angles to the walls), so the
  // discrete solution is rho g (H - y) up to the solver's tolerance. The clamp of §3.6.2
  // changes the one-sided rows next to the walls and the pressure is off by percents.
  EXPECT_LT(hydrostatic_error("none"), 1e-4);
  EXPECT_GT(hydrostatic_error("all"), 1e-2);
}

/// Largest acceleration of a five-point filament of spray, nearly on a line, above the still tank
/// after one step (Lobovsky 2D at 2.5 mm: such a point got 4e5 m/s^2 and flew off at 80 m/s).
double filament_acceleration(double gradient_resolution) {
  const double d = 0.05;
  Tank t = still_tank(d);
  const std::size_t first = t.points.size();
  const V2 a(0.5, 0.8), along(0.794, -0.175), across(0.175, 0.794);
  for (int k = 0; k < 5; ++k) t.points.push_back(a + 0.8 * k * d * along + (k == 1 ? 2e-3 * d : 0.0) * across);
  SolverSettings s;
  s.spacing = d;
  s.initial_time_step = 1e-4;
  s.gradient_resolution = gradient_resolution;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  solver.step();
  const auto& c = solver.cloud();
  double worst = 0;
  for (std::size_t k = first; k < first + 5; ++k) worst = std::max(worst, c.acceleration[k].norm());
  return worst;
}

TEST(FluidSolver, NearlyFlatStencilGetsNoPressureForceAcrossIt) {
  EXPECT_LT(filament_acceleration(1e-2), 3 * 9.81);  // free fall, plus at most the pull along it
  EXPECT_GT(filament_acceleration(0.0), 100 * 9.81);  // (3.10) across the filament, unguarded
}

/// The still tank after one step at rest, then one step with a converging velocity field
/// u = -a (x - 0.5, 0): fluid pressures before and after the second step.
std::pair<std::vector<double>, std::vector<double>> squeezed_tank_pressures(double sound_speed) {
  const double d = 0.05;
  Tank t = still_tank(d);
  SolverSettings s;
  s.spacing = d;
  s.fixed_time_step = true;
  s.time_step = 1e-3;
  s.sound_speed = sound_speed;
  s.max_error = 1e-12;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  solver.step();
  std::vector<double> before, after;
  std::vector<V2> u;
  for (Index i = 0; i < solver.fluid_size(); ++i) {
    before.push_back(solver.cloud().pressure[i]);
    u.push_back(V2(-0.5 * (solver.cloud().position[i].x() - 0.5), 0));
  }
  solver.set_fluid_velocity(u);
  solver.step();
  for (Index i = 0; i < solver.fluid_size(); ++i) after.push_back(solver.cloud().pressure[i]);
  return {before, after};
}

TEST(FluidSolver, QuasiCompressibleRowsRelaxTowardsTheIncompressiblePressure) {
  // lap p - (p - p_n) / (c_S dt)^2 = rho lambda_F div u: a steady field is unchanged (the tank at
  // rest stays exactly hydrostatic), a sudden source moves the pressure only part of the way from
  // p_n towards the incompressible answer, and all of it as c_S grows.
  const auto [p0, inc] = squeezed_tank_pressures(0.0);
  const auto [q0, slow] = squeezed_tank_pressures(20.0);
  const auto [r0, fast] = squeezed_tank_pressures(1e4);
  double change_inc = 0, change_slow = 0, off_fast = 0, off_rest = 0;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    change_inc += std::abs(inc[i] - p0[i]);
    change_slow += std::abs(slow[i] - q0[i]);
    off_fast = std::max(off_fast, std::abs(fast[i] - inc[i]));
    off_rest = std::max(off_rest, std::abs(q0[i] - p0[i]));
  }
  EXPECT_LT(off_rest, 1e-6 * 1000 * 9.81 * 0.5);     // the first step is solved incompressible
  EXPECT_GT(change_inc, 1e-3 * 1000 * 9.81 * 0.5 * p0.size());  // the squeeze moves the pressure
  // c_S dt = 20 mm against a tank 1 m wide: its large-scale pressure moves by 1.3 % (measured)
  EXPECT_LT(change_slow, 0.1 * change_inc);
  EXPECT_GT(change_slow, 0.0);
  EXPECT_LT(off_fast, 1e-2 * change_inc / p0.size());  // measured 0.17 % of the mean change
  Tank t = still_tank(0.05);
  SolverSettings s;
  s.spacing = 0.05;
  s.sound_speed = 2.0;
  FluidSolver<2, double> rest(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
  for (int k = 0; k < 5; ++k) rest.step();
  double worst = 0;
  for (Index i = 0; i < rest.fluid_size(); ++i)
    worst = std::max(worst, std::abs(rest.cloud().pressure[i] - 1000 * 9.81 * (0.5 - rest.cloud().position[i].y())));
  EXPECT_LT(worst / (1000 * 9.81 * 0.5), 1e-3);
}

TEST(FluidSolver, BadSettingsNameTheSetting) {
  Tank t = still_tank(0.05);
  SolverSettings s;
  s.spacing = -1;
  try {
    FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SolverSettings.spacing"), std::string::npos);
  }
}

// A tank moved at a constant speed with its water started at that speed (Galilean invariance):
// the water stays at rest relative to the tank, the load on the tank is the water's weight, and
// the tank is where its law puts it (bodies.cpp, docs/decisions/018-moving-walls-in-the-step.md).
TEST(FluidSolver, ATankTranslatingWithItsWaterCarriesIt) {
  const double d = 0.05;
  Tank t = still_tank(d);
  SolverSettings s;
  s.spacing = d;
  FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2(0.4, 0.0));
  PrescribedMotion<2> law(V2(0.5, 0.5));
  law.set_velocity_table({0.0}, {V2(0.4, 0.0)});
  EXPECT_EQ(solver.add_body("tank", {0}, law), 0);
  EXPECT_THROW(solver.add_body("again", {0}, law), std::invalid_argument);  // a patch moves with one body
  while (solver.time() < 0.3) solver.step();
  const BodyState<2> b = solver.body_state(0);
  EXPECT_NEAR(b.motion.centre.x(), 0.5 + 0.4 * solver.time(), 1e-12);
  double dev = 0;
  for (Index i = 0; i < solver.fluid_size(); ++i) dev = std::max(dev, (solver.cloud().velocity[i] - V2(0.4, 0.0)).norm());
  EXPECT_LT(dev, 5e-3);
  const double weight = 1000 * 9.81 * 0.5 * 1.0;
  EXPECT_NEAR(b.loads.force.y() / -weight, 1.0, 0.01);
  EXPECT_LT(std::abs(b.loads.force.x()), 0.01 * weight);
}

TEST(PrescribedMotion, OscillationAboutTheCentreOfGravity) {
  PrescribedMotion<2> law(V2(1.0, 2.0));
  law.set_oscillation(V2(0.1, 0.0), 0.2, 2.0, 0.0);  // 0.2 rad amplitude
  const auto m = law(0.5);  // a quarter period: the largest displacement and angle, at rest
  EXPECT_NEAR(m.centre.x(), 1.1, 1e-14);
  EXPECT_NEAR(m.velocity.norm(), 0.0, 1e-14);
  EXPECT_NEAR(m.angular_velocity, 0.0, 1e-14);
  // the centre of gravity maps onto its displaced self; a point 1 m above it turns by 0.2 rad
  EXPECT_NEAR((m.pose.to_world(V2(1.0, 2.0)) - m.centre).norm(), 0.0, 1e-14);
  const V2 top = m.pose.to_world(V2(1.0, 3.0)) - m.centre;
  EXPECT_NEAR(std::atan2(-top.x(), top.y()), 0.2, 1e-14);
  // (2.55) at that instant: alpha x r only (omega = 0), alpha = -(2 pi / T)^2 0.2
  const double alpha = -std::pow(2 * M_PI / 2.0, 2) * 0.2;
  EXPECT_NEAR(m.angular_acceleration, alpha, 1e-12);
  const V2 a = m.point_acceleration(m.centre + V2(0.0, 1.0));
  EXPECT_NEAR(a.x(), -alpha - std::pow(2 * M_PI / 2.0, 2) * 0.1, 1e-12);
}


TEST(FluidSolver, AnInletMakesTheCurrentsVolumeFlux) {
  // A channel 2 m long with 0.5 m of water: an inlet at x = 0 fed by a 0.2 m/s current, an open
  // end at x = 2 m. Each of the 10 lanes under the surface makes U dt / Delta points a step: in
  // t = 2 s the inlet makes U h t / Delta^2 = 80 points (a lane's last one may still be behind), as
  // many leave, and the point count stays.
  const double d = 0.05, U = 0.2;
  std::vector<Patch<2, double>> solids{
      make_polyline<double>("floor", PatchType::solid, {V2(0, 0), V2(2, 0)}, false),
      make_polyline<double>("inlet", PatchType::solid, {V2(0, 0), V2(0, 1)}, false),
      make_polyline<double>("outlet", PatchType::solid, {V2(2, 0), V2(2, 1)}, false)};
  std::vector<V2> points;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 40; ++i) points.push_back(V2((i + 0.5) * d, (j + 0.5) * d));
  std::vector<WallCondition<2, double>> walls(3);
  walls[0].free_slip = true;
  walls[1].inlet = true;
  walls[2].open = true;
  SolverSettings s;
  s.spacing = d;
  s.viscosity = 1e-6;
  FluidSolver<2, double> solver(s, solids, walls, points, V2(U, 0));
  EXPECT_THROW(solver.add_inlet(0, nullptr, Vec<2, double>::Zero()), std::invalid_argument);  // not an inlet
  solver.add_inlet(1, std::make_shared<waves::UniformCurrent>(waves::Vec3d(U, 0, 0)), Vec<2, double>(0, 0.5));
  EXPECT_THROW(solver.add_inlet(1, nullptr, Vec<2, double>::Zero()), std::invalid_argument);  // fed twice
  EXPECT_EQ(solver.inlets()[0].lanes.size(), 20u);  // the patch is 1 m high: lanes above the water too
  while (solver.time() < 2.0) solver.step(2.0 - solver.time());
  const Index made = solver.total_created();
  EXPECT_NEAR(double(made), U * 0.5 * 2.0 / (d * d), 10.0);
  EXPECT_NEAR(double(solver.fluid_size()), 400.0, 10.0);
  double umean = 0;
  for (Index i = 0; i < solver.fluid_size(); ++i) umean += solver.cloud().velocity[i][0];
  EXPECT_NEAR(umean / double(solver.fluid_size()), U, 0.01 * U);
}

}  // namespace
}  // namespace gw

namespace gw {

TEST(RelaxationZone, WeightingsFallFromOneToZero) {
  for (auto w : {RelaxationWeighting::exponential, RelaxationWeighting::spiky, RelaxationWeighting::bell}) {
    EXPECT_DOUBLE_EQ(relaxation_weight(w, 3.5, 0.0), 1.0);
    EXPECT_NEAR(relaxation_weight(w, 3.5, 1.0), 0.0, 1e-15);
    double last = 1.0;
    for (double x = 0.05; x <= 1.0; x += 0.05) {
      const double a = relaxation_weight(w, 3.5, x);
      EXPECT_LE(a, last);
      last = a;
    }
  }
  // (3.102) at beta = 3.5 is close to (3.103) at beta = 4.5 (the thesis's figure 3.16)
  for (double x = 0.1; x < 1.0; x += 0.1)
    EXPECT_NEAR(relaxation_weight(RelaxationWeighting::exponential, 3.5, x),
                relaxation_weight(RelaxationWeighting::spiky, 4.5, x), 0.06);
  // the bell has zero slope at both faces
  const double e = 1e-4;
  EXPECT_NEAR((1.0 - relaxation_weight(RelaxationWeighting::bell, 0, e)) / e, 0.0, 1e-6);
  EXPECT_LT(relaxation_weight(RelaxationWeighting::bell, 0, 1.0 - e) / e, 20 * e);  // alpha ~ 10 (1 - x)^2
}

TEST(RelaxationZone, ImposesItsTargetAndDampsSloshing) {
  const double d = 0.05;
  Tank t = still_tank(d);
  SolverSettings s;
  s.spacing = d;
  // a uniform upward current imposed on the right third: alpha < 0.007 beyond x_R = 0.5 (spiky, beta 0.01)
  {
    FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
    RelaxationZone<2> z;
    z.name = "lift";
    z.lo = V2(0.6, -0.1);
    z.hi = V2(1.0, 1.0);
    z.weighting = RelaxationWeighting::spiky;
    z.beta = 0.01;
    z.field = std::make_shared<waves::UniformCurrent>(waves::Vec3d(0, 0, 0.1));
    solver.add_relaxation_zone(z);
    const double dt = solver.step().dt;
    int checked = 0;
    for (Index i = 0; i < solver.fluid_size(); ++i) {  // the step relaxes at the start positions
      const V2 start = solver.cloud().position[i] - dt * solver.cloud().velocity[i];
      const double xr = relaxation_coordinate(z, start);
      if (xr >= 0.55) {
        EXPECT_LT((solver.cloud().velocity[i] - V2(0, 0.1)).norm(), 0.01);
        ++checked;
      } else if (xr < 0 && start.x() < 0.35) {
        EXPECT_LT(solver.cloud().velocity[i].norm(), 0.05);
      }
    }
    EXPECT_GT(checked, 20);
    RelaxationZone<2> bad = z;
    bad.hi = bad.lo;
    EXPECT_THROW(solver.add_relaxation_zone(bad), std::invalid_argument);
  }
  // a sloshing start (the first mode's potential flow, grad of cos(pi x) cosh(pi y)): still-water
  // zones at both ends take the energy out
  std::vector<V2> u0(t.points.size());
  const double pi = 3.14159265358979;
  for (std::size_t i = 0; i < u0.size(); ++i) {
    const double x = t.points[i].x(), y = t.points[i].y();
    u0[i] = 0.05 * V2(-std::sin(pi * x) * std::cosh(pi * y), std::cos(pi * x) * std::sinh(pi * y));
  }
  double energy[2];
  for (int zones = 0; zones < 2; ++zones) {
    FluidSolver<2, double> solver(s, t.solids, {WallCondition<2, double>{}}, t.points, V2::Zero());
    solver.set_fluid_velocity(u0);
    if (zones) {
      RelaxationZone<2> left, right;
      left.name = "left";
      left.lo = V2(0.0, -0.1);
      left.hi = V2(0.3, 1.0);
      left.outer_side = -1;
      right = left;
      right.name = "right";
      right.lo = V2(0.7, -0.1);
      right.hi = V2(1.0, 1.0);
      right.outer_side = 1;
      solver.add_relaxation_zone(left);
      solver.add_relaxation_zone(right);
    }
    // the largest kinetic energy over a period (T_1 = 1.18 s) two periods on
    while (solver.time() < 2 * 1.18) solver.step();
    energy[zones] = 0;
    while (solver.time() < 3 * 1.18) energy[zones] = std::max(energy[zones], solver.step().kinetic_energy);
    EXPECT_EQ(solver.total_removed(), 0);
  }
  EXPECT_LT(energy[1], 0.3 * energy[0]) << energy[0] << " " << energy[1];
}

}  // namespace gw
