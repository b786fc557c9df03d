// Flood fill of the initial fluid (thesis §4.2.1): point counts of the clearance rule in a
// rectangular tank (aligned and misaligned lattices), a dam-break column bounded by a
// free-surface patch, separate regions and duplicate flood points, an obstacle compared with a
// node-by-node reference, moved patches, determinism, and the errors for unenclosed flood points.
#include <algorithm>
#include <cmath>
#include <string>

#include "greenwater/flood_fill.hpp"
#include "greenwater/parallel.hpp"
#include "test_shapes.hpp"
#include "test_support.hpp"

namespace gw {

namespace {

template <int D, class R>
Vec<D, R> vec(double x, double y, double z = 0.0) {
  Vec<D, R> v;
  v[0] = R(x);
  v[1] = R(y);
  if constexpr (D == 3) v[2] = R(z);
  return v;
}

template <int D, class R>
FloodFillSettings<D, R> settings(double spacing, const Vec<D, R>& lo, const Vec<D, R>& hi,
                                 std::vector<Vec<D, R>> flood_points) {
  FloodFillSettings<D, R> s;
  s.spacing = R(spacing);
  s.lo = lo;
  s.hi = hi;
  s.flood_points = std::move(flood_points);
  return s;
}

template <int D, class R>
FloodFillResult<D, R> fill(const std::vector<Patch<D, R>>& patches, const FloodFillSettings<D, R>& s) {
  return flood_fill<D, R>({patches.data(), Index(patches.size())}, s);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// Points in lattice order: z, then y, then x increasing.
template <int D, class R>
bool in_lattice_order(const std::vector<Vec<D, R>>& x, Index begin, Index end) {
  for (Index i = begin + 1; i < end; ++i) {
    bool less = false, decided = false;
    for (int a = D - 1; a >= 0 && !decided; --a)
      if (x[i - 1][a] != x[i][a]) less = x[i - 1][a] < x[i][a], decided = true;
    if (!less) return false;
  }
  return true;
}

}  // namespace

template <class C>
class FloodFill : public ::testing::Test {};
TYPED_TEST_SUITE(FloodFill, test::AllConfigs);

TYPED_TEST(FloodFill, RectangularTankGetsOnePointPerCellHalfASpacingFromTheWalls) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const double dx = D == 2 ? 0.05 : 0.1;
  const Vec<D, R> lo = Vec<D, R>::Zero(), hi = vec<D, R>(1.0, 0.5, 0.4);
  const std::vector<Patch<D, R>> patches{make_box<D, R>("tank", PatchType::solid, lo, hi)};
  const FloodFillResult<D, R> r = fill(patches, settings<D, R>(dx, lo, hi, {vec<D, R>(0.3, 0.2, 0.1)}));
  const Index expected = D == 2 ? 20 * 10 : 10 * 5 * 4;
  ASSERT_EQ(Index(r.points.size()), expected);
  EXPECT_EQ(r.regions(), 1);
  EXPECT_EQ(r.region_offsets, (std::vector<Index>{0, expected}));
  EXPECT_EQ(r.region_of_flood_point, std::vector<Index>{0});
  EXPECT_EQ(r.lattice_dims[0], 10 * (D == 2 ? 2 : 1));
  EXPECT_TRUE(in_lattice_order(r.points, 0, expected));
  double nearest = 1e30;
  for (const auto& x : r.points) {
    const double d = closest_point(patches[0], x).distance;
    EXPECT_GE(d, flood_fill_clearance * dx);
    nearest = std::min(nearest, d);
  }
  EXPECT_NEAR(nearest, 0.5 * dx, 1e-5);
}

TYPED_TEST(FloodFill, MisalignedLatticeKeepsTheClearanceRule) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const double dx = D == 2 ? 0.05 : 0.1;
  const Vec<D, R> tank = vec<D, R>(1.0, 0.5, 0.4);
  const Vec<D, R> lo = Vec<D, R>::Constant(R(-0.27)), hi = tank + Vec<D, R>::Constant(R(0.3));
  const std::vector<Patch<D, R>> patches{make_box<D, R>("tank", PatchType::solid, Vec<D, R>::Zero(), tank)};
  const FloodFillResult<D, R> r = fill(patches, settings<D, R>(dx, lo, hi, {vec<D, R>(0.5, 0.25, 0.2)}));
  // Inside an axis-aligned box the distance to the walls is the smallest distance to a face, so
  // the count of the rule "distance > clearance" is a product over the axes.
  Index expected = 1;
  for (int a = 0; a < D; ++a) {
    Index n = 0;
    for (Index k = 0; k < r.lattice_dims[a]; ++k) {
      const double x = double(lo[a]) + (k + 0.5) * dx;
      n += x > flood_fill_clearance * dx + 1e-6 && double(tank[a]) - x > flood_fill_clearance * dx + 1e-6;
    }
    expected *= n;
  }
  EXPECT_EQ(Index(r.points.size()), expected);
  for (const auto& x : r.points) {
    const double d = closest_point(patches[0], x).distance;
    EXPECT_GT(d, flood_fill_clearance * dx);
  }
}

TYPED_TEST(FloodFill, DamBreakColumnBoundedByAFreeSurfacePatch) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const double dx = D == 2 ? 0.02 : 0.05, a = 0.2, h = 0.4, w = 0.2;
  const Vec<D, R> lo = Vec<D, R>::Zero(), hi = vec<D, R>(1.0, D == 2 ? 0.6 : w, 0.6);
  const auto column = [&](double front) {
    std::vector<Patch<D, R>> p{make_box<D, R>("tank", PatchType::solid, lo, hi)};
    if constexpr (D == 2) {
      p.push_back(make_polyline<R>("water", PatchType::free_surface,
                                   {vec<2, R>(front, 0), vec<2, R>(front, h), vec<2, R>(0, h)}, false));
    } else {
      // The top z = h and the front x = front of the column, open at the tank walls.
      p.push_back(make_triangle_mesh<R>(
          "water", PatchType::free_surface,
          {vec<3, R>(0, 0, h), vec<3, R>(front, 0, h), vec<3, R>(front, w, h), vec<3, R>(0, w, h),
           vec<3, R>(front, 0, 0), vec<3, R>(front, w, 0)},
          {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2}));
    }
    return p;
  };
  const Vec<D, R> source = D == 2 ? vec<D, R>(0.1, 0.2) : vec<D, R>(0.1, 0.1, 0.2);
  const auto s = settings<D, R>(dx, lo, hi, {source});
  // Front on a cell face: (a/dx)(h/dx)(w/dx) points, exactly the column's cells.
  const int na = int(std::lround(a / dx)), nh = int(std::lround(h / dx)), nw = D == 2 ? 1 : int(std::lround(w / dx));
  FloodFillResult<D, R> r = fill(column(a), s);
  EXPECT_EQ(Index(r.points.size()), na * nh * nw);
  for (const auto& x : r.points) {
    EXPECT_LT(x[0], R(a));
    EXPECT_LT(x[D - 1], R(h));
  }
  // Front 3/4 of a spacing further: the next column of cell centres is on the fluid side and is
  // kept although it is only dx/4 from the free surface (no clearance from free surfaces).
  r = fill(column(a + 0.75 * dx), s);
  EXPECT_EQ(Index(r.points.size()), (na + 1) * nh * nw);
}

TYPED_TEST(FloodFill, SeparateRegionsAndFloodPointsSharingARegion) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const double dx = 0.1;
  const Vec<D, R> lo = Vec<D, R>::Zero(), hi = vec<D, R>(2.0, 1.0, 0.5);
  std::vector<Patch<D, R>> patches{make_box<D, R>("tank", PatchType::solid, lo, hi)};
  if constexpr (D == 2)
    patches.push_back(make_polyline<R>("divider", PatchType::solid, {vec<2, R>(1, 0), vec<2, R>(1, 1)}, false));
  else
    patches.push_back(make_quad<R>("divider", PatchType::solid, vec<3, R>(1, 0, 0), vec<3, R>(1, 1, 0),
                                   vec<3, R>(1, 1, 0.5), vec<3, R>(1, 0, 0.5)));
  const FloodFillResult<D, R> r = fill(
      patches, settings<D, R>(dx, lo, hi, {vec<D, R>(0.5, 0.5, 0.25), vec<D, R>(1.5, 0.5, 0.25), vec<D, R>(0.2, 0.8, 0.1)}));
  const Index half = D == 2 ? 10 * 10 : 10 * 10 * 5;
  EXPECT_EQ(r.regions(), 2);
  EXPECT_EQ(r.region_of_flood_point, (std::vector<Index>{0, 1, 0}));
  EXPECT_EQ(r.region_offsets, (std::vector<Index>{0, half, 2 * half}));
  for (Index i = 0; i < 2 * half; ++i) EXPECT_EQ(r.points[i][0] < R(1), i < half);
  EXPECT_TRUE(in_lattice_order(r.points, 0, half));
  EXPECT_TRUE(in_lattice_order(r.points, half, 2 * half));
}

TYPED_TEST(FloodFill, ObstacleEqualsANodeByNodeReferenceForAnyThreadCount) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const double dx = D == 2 ? 0.05 : 0.1;
  const Vec<D, R> lo = Vec<D, R>::Zero(), hi = Vec<D, R>::Constant(R(2)), c = Vec<D, R>::Ones();
  std::vector<Patch<D, R>> patches{make_box<D, R>("tank", PatchType::solid, lo, hi)};
  if constexpr (D == 2)
    patches.push_back(test::circle_polygon<R>(64, 0.5, c));
  else
    patches.push_back(test::icosphere<R>(2, 0.5, c));
  FloodFillResult<D, R> r[2];
  for (int t : {1, 2}) {
    set_openmp_threads(t);
    r[t - 1] = fill(patches, settings<D, R>(dx, lo, hi, {vec<D, R>(0.2, 0.2, 0.2)}));
  }
  set_openmp_threads(2);
  EXPECT_EQ(r[0].points, r[1].points);
  // Reference: every lattice node clear of both patches and outside the obstacle, in lattice order.
  std::vector<Vec<D, R>> want;
  const Index n = r[0].lattice_dims[0];
  for (Index g = 0; g < (D == 2 ? n * n : n * n * n); ++g) {
    Vec<D, R> x;
    Index rest = g;
    for (int a = 0; a < D; ++a, rest /= n) x[a] = R(double(lo[a]) + (rest % n + 0.5) * double(R(dx)));
    bool keep = !inside(patches[1], x);
    for (const auto& p : patches) keep = keep && closest_point(p, x).distance > R(flood_fill_clearance * dx);
    if (keep) want.push_back(x);
  }
  EXPECT_EQ(r[0].points.size(), want.size());
  EXPECT_EQ(r[0].points, want);
  EXPECT_GT(want.size(), std::size_t(D == 2 ? 1000 : 5000));
}

TYPED_TEST(FloodFill, MovedPatchesAreFilledWhereTheyAre) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const double dx = D == 2 ? 0.05 : 0.1;
  Patch<D, R> tank = make_box<D, R>("tank", PatchType::solid, Vec<D, R>::Zero(), Vec<D, R>::Ones());
  RigidTransform<D, R> t;  // a quarter turn about z, then 3 along x: the tank covers [2, 3] x [0, 1] (x [0, 1])
  t.rotation.setIdentity();
  t.rotation(0, 0) = t.rotation(1, 1) = R(0);
  t.rotation(0, 1) = R(-1);
  t.rotation(1, 0) = R(1);
  t.translation = vec<D, R>(3, 0, 0);
  tank.set_transform(t);
  const std::vector<Patch<D, R>> patches{tank};
  const Vec<D, R> lo = vec<D, R>(2, 0, 0), hi = vec<D, R>(3, 1, 1);
  const FloodFillResult<D, R> r = fill(patches, settings<D, R>(dx, lo, hi, {vec<D, R>(2.5, 0.5, 0.5)}));
  EXPECT_EQ(Index(r.points.size()), D == 2 ? 400 : 1000);
}

TYPED_TEST(FloodFill, FloodPointOutsideEveryClosedRegionIsReported) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const Vec<D, R> lo = Vec<D, R>::Constant(R(-1)), hi = Vec<D, R>::Constant(R(2));
  const std::vector<Patch<D, R>> tank{
      make_box<D, R>("tank", PatchType::solid, Vec<D, R>::Zero(), Vec<D, R>::Ones())};
  std::string e = error_of([&] {
    fill(tank, settings<D, R>(0.1, lo, hi, {Vec<D, R>::Constant(R(0.5)), Vec<D, R>::Constant(R(-0.5))}));
  });
  EXPECT_NE(e.find("flood_fill: flood point 1 at (-0.5, -0.5"), std::string::npos) << e;
  EXPECT_NE(e.find("is not in a closed region"), std::string::npos) << e;
  EXPECT_NE(e.find("move the flood point into a closed region"), std::string::npos) << e;
  // An open tank (no lid) does not enclose its flood point either.
  std::vector<Patch<D, R>> open;
  if constexpr (D == 2) {
    open.push_back(make_polyline<R>("tank", PatchType::solid,
                                    {vec<2, R>(0, 1), vec<2, R>(0, 0), vec<2, R>(1, 0), vec<2, R>(1, 1)}, false));
  } else {
    const Patch<3, R> box = tank[0];
    std::vector<Index> idx;
    for (Index p = 0; p < box.size(); ++p) {
      R top = 1;
      for (int k = 0; k < 3; ++k) top = std::min(top, box.vertices()[box.primitives()[p][k]][2]);
      if (top == R(1)) continue;  // drop the lid
      for (int k = 0; k < 3; ++k) idx.push_back(box.primitives()[p][k]);
    }
    open.push_back(make_triangle_mesh<R>("tank", PatchType::solid, box.vertices(), idx));
  }
  e = error_of([&] { fill(open, settings<D, R>(0.1, lo, hi, {Vec<D, R>::Constant(R(0.5))})); });
  EXPECT_NE(e.find("flood point 0"), std::string::npos) << e;
  EXPECT_NE(e.find("not in a closed region"), std::string::npos) << e;
  // Outside the bounding box.
  e = error_of([&] { fill(tank, settings<D, R>(0.1, lo, hi, {Vec<D, R>::Constant(R(3))})); });
  EXPECT_NE(e.find("flood point 0 at (3, 3"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the bounding box"), std::string::npos) << e;
  // Input checks.
  EXPECT_THROW(fill(tank, settings<D, R>(0.0, lo, hi, {Vec<D, R>::Constant(R(0.5))})), std::invalid_argument);
  EXPECT_THROW(fill(tank, settings<D, R>(0.1, lo, hi, {})), std::invalid_argument);
  EXPECT_THROW(fill(tank, settings<D, R>(5.0, lo, hi, {Vec<D, R>::Constant(R(0.5))})), std::invalid_argument);
}

}  // namespace gw
