// The flow solver over every (dimension, precision) of the library (instantiations.inc): still
// water stays hydrostatic, a small dam break runs and conserves its points, and a run repeats
// bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <vector>

#include "greenwater/solver/fluid_solver.hpp"

namespace gw {
namespace {

template <int D, class R>
struct Config {
  static constexpr int Dim = D;
  using Real = R;
};

template <class C>
class FluidSolverInstantiation : public ::testing::Test {};

using Configs = ::testing::Types<Config<2, float>, Config<2, double>, Config<3, float>, Config<3, double>>;
TYPED_TEST_SUITE(FluidSolverInstantiation, Configs);

/// A block of fluid points of spacing d filling [0, size] (first layer d/2 inside its faces),
/// in a box tank [0, tank]; gravity along the last axis.
template <int Dim, class Real>
struct Block {
  std::vector<Patch<Dim, Real>> solids;
  std::vector<Vec<Dim, Real>> points;
  SolverSettings settings;
};

template <int Dim, class Real>
Block<Dim, Real> block(double d, const Vec<Dim, double>& size, const Vec<Dim, double>& tank) {
  Block<Dim, Real> b;
  b.solids.push_back(make_box<Dim, Real>("tank", PatchType::solid, Vec<Dim, Real>::Zero(), tank.template cast<Real>()));
  Vec<Dim, int> n;
  for (int a = 0; a < Dim; ++a) n[a] = int(std::lround(size[a] / d));
  Vec<Dim, int> k = Vec<Dim, int>::Zero();
  while (k[Dim - 1] < n[Dim - 1]) {
    Vec<Dim, Real> x;
    for (int a = 0; a < Dim; ++a) x[a] = Real((k[a] + 0.5) * d);
    b.points.push_back(x);
    for (int a = 0; a < Dim; ++a) {
      if (++k[a] < n[a] || a == Dim - 1) break;
      k[a] = 0;
    }
  }
  b.settings.spacing = d;
  b.settings.gravity = {0, 0, 0};
  b.settings.gravity[Dim - 1] = -9.81;
  return b;
}

template <int Dim, class Real>
std::vector<WallCondition<Dim, Real>> walls() {
  return {WallCondition<Dim, Real>{}};
}

TYPED_TEST(FluidSolverInstantiation, StillWaterIsHydrostatic) {
  constexpr int Dim = TypeParam::Dim;
  using Real = typename TypeParam::Real;
  const double d = Dim == 2 ? 0.05 : 0.1, depth = 0.5;
  Vec<Dim, double> size = Vec<Dim, double>::Constant(1.0), tank = Vec<Dim, double>::Constant(1.0);
  size[Dim - 1] = depth;
  auto b = block<Dim, Real>(d, size, tank);
  const double rgh = 1000 * 9.81 * depth;
  // without the density-error source every row is exact for the hydrostatic field (single
  // precision leaves its rounding); with it (the default, 0.02) the source answers the PBD
  // density's deviation at the free surface and the corners: measured 1.06e-3 of rho g H in 2D
  // double after 5 steps (2.5e-4 on the case layer's fill); in 3D single precision 3.9e-3, with
  // spurious speeds of 0.3 % of sqrt(g H). Without the source the rows are exact, but the PBD's
  // density over 2 Delta reads the tank's corners as compressed and moves their points: measured
  // 1.2e-4 (2D) and 3.6e-4 (3D) of rho g H in double after 5 steps (within 1e-4 at h_P = 1.6 Delta)
  for (const bool source : {false, true}) {
    SolverSettings st = b.settings;
    if (!source) st.density_source = 0.0;
    FluidSolver<Dim, Real> solver(st, b.solids, walls<Dim, Real>(), b.points, Vec<Dim, Real>::Zero());
    StepReport r;
    for (int s = 0; s < 5; ++s) r = solver.step();
    const auto& c = solver.cloud();
    double worst = 0;
    for (Index i = 0; i < solver.fluid_size(); ++i)
      worst = std::max(worst, std::abs(double(c.pressure[i]) - 1000 * 9.81 * (depth - double(c.position[i][Dim - 1]))));
    const bool single = std::is_same_v<Real, float>;
    const double tolerance = source ? (single && Dim == 3 ? 8e-3 : 2e-3) : single ? 1e-3 : 5e-4;
    EXPECT_LT(worst / rgh, tolerance) << (source ? "with" : "without") << " the density-error source";
    EXPECT_LT(r.max_speed, (source && single ? 6e-3 : 1e-3) * std::sqrt(9.81 * depth));
    EXPECT_EQ(solver.total_removed(), 0);
  }
}

/// A column 0.2 wide and 0.4 high (0.1 deep in 3D) released in a tank 0.8 long, 20 steps.
template <int Dim, class Real>
FluidSolver<Dim, Real> dam_break() {
  const double d = Dim == 2 ? 0.02 : 0.025;
  Vec<Dim, double> size = Vec<Dim, double>::Constant(0.1), tank = Vec<Dim, double>::Constant(0.1);
  size[0] = 0.2;
  size[Dim - 1] = 0.4;
  tank[0] = 0.8;
  tank[Dim - 1] = 0.6;
  auto b = block<Dim, Real>(d, size, tank);
  return FluidSolver<Dim, Real>(b.settings, b.solids, walls<Dim, Real>(), b.points, Vec<Dim, Real>::Zero());
}

TYPED_TEST(FluidSolverInstantiation, DamBreakRunsAndKeepsItsPoints) {
  constexpr int Dim = TypeParam::Dim;
  using Real = typename TypeParam::Real;
  auto solver = dam_break<Dim, Real>();
  const Index n = solver.fluid_size();
  const double volume = solver.fluid_volume();
  for (int s = 0; s < 20; ++s) solver.step();
  const auto& c = solver.cloud();
  double front = 0;
  for (Index i = 0; i < solver.fluid_size(); ++i) {
    ASSERT_TRUE(c.position[i].allFinite());
    front = std::max(front, double(c.position[i][0]));
  }
  EXPECT_EQ(solver.fluid_size(), n);
  EXPECT_GT(solver.time(), 0.02);
  // the front has left the column (at 0.19) and moves at about 2 sqrt(g H) = 4 m/s
  EXPECT_GT(front, 0.2 + 0.5 * 9.81 * solver.time() * solver.time());
  EXPECT_NEAR(solver.fluid_volume() / volume, 1.0, 0.03);
}

TYPED_TEST(FluidSolverInstantiation, RunsRepeatBitForBit) {
  constexpr int Dim = TypeParam::Dim;
  using Real = typename TypeParam::Real;
  auto a = dam_break<Dim, Real>();
  auto b = dam_break<Dim, Real>();
  for (int s = 0; s < 10; ++s) {
    a.step();
    b.step();
  }
  ASSERT_EQ(a.fluid_size(), b.fluid_size());
  for (Index i = 0; i < a.fluid_size(); ++i) {
    ASSERT_EQ(a.cloud().position[i], b.cloud().position[i]) << i;
    ASSERT_EQ(a.cloud().velocity[i], b.cloud().velocity[i]) << i;
    ASSERT_EQ(a.cloud().pressure[i], b.cloud().pressure[i]) << i;
  }
}

TYPED_TEST(FluidSolverInstantiation, ContinuesFromItsSavedStateBitForBit) {
  constexpr int Dim = TypeParam::Dim;
  using Real = typename TypeParam::Real;
  auto a = dam_break<Dim, Real>();
  for (int s = 0; s < 20; ++s) a.step();
  const std::string state = a.save_state();
  auto b = dam_break<Dim, Real>();  // as a restart builds it: the same case, then the state
  b.load_state(state);
  EXPECT_EQ(b.steps(), a.steps());
  EXPECT_EQ(b.time(), a.time());
  for (int s = 0; s < 10; ++s) {  // across a Morton sort (every 25 steps)
    a.step();
    b.step();
  }
  ASSERT_EQ(a.cloud().size(), b.cloud().size());
  for (Index i = 0; i < a.cloud().size(); ++i) {
    ASSERT_EQ(a.cloud().position[i], b.cloud().position[i]) << i;
    ASSERT_EQ(a.cloud().velocity[i], b.cloud().velocity[i]) << i;
    ASSERT_EQ(a.cloud().pressure[i], b.cloud().pressure[i]) << i;
  }
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.time(), b.time());
}

TYPED_TEST(FluidSolverInstantiation, RefusesAStateItCannotContinue) {
  constexpr int Dim = TypeParam::Dim;
  using Real = typename TypeParam::Real;
  auto a = dam_break<Dim, Real>();
  a.step();
  const std::string state = a.save_state();
  const double time = a.time();
  EXPECT_THROW(a.load_state(state.substr(0, state.size() / 2)), std::invalid_argument);
  EXPECT_THROW(a.load_state("not a state"), std::invalid_argument);
  auto other = dam_break<(Dim == 2 ? 3 : 2), Real>();
  EXPECT_THROW(a.load_state(other.save_state()), std::invalid_argument);
  EXPECT_EQ(a.time(), time);  // a failed load leaves the solver as it was
  EXPECT_EQ(a.save_state(), state);
}

}  // namespace
}  // namespace gw
