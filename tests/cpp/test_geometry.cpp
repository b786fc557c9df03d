// Boundary geometry (thesis §3.4.2, §4.2.3): BVH closest points against the brute-force loop
// over primitives, normal and pseudo-normal conventions, rigid transforms, radius-limited and
// batched queries, watertight segment tests, winding-number inside tests, input errors, and
// the optional Embree engine against the portable BVH.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "greenwater/geometry.hpp"
#include "greenwater/parallel.hpp"
#include "test_shapes.hpp"
#include "test_support.hpp"

namespace gw {

namespace {

template <int D, class R>
Patch<D, R> unit_box(PatchType type = PatchType::solid) {
  return make_box<D, R>("box", type, Vec<D, R>::Zero(), Vec<D, R>::Ones());
}

/// The test shapes of each dimension: the unit box and the curved shape (star / icosphere).
template <int D, class R>
std::vector<Patch<D, R>> shapes() {
  std::vector<Patch<D, R>> s;
  s.push_back(make_box<D, R>("box", PatchType::solid, Vec<D, R>::Constant(R(-0.5)), Vec<D, R>::Constant(R(0.75))));
  s.push_back(test::curved_shape<D, R>());
  return s;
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

}  // namespace

template <class C>
class Geometry : public ::testing::Test {};
TYPED_TEST_SUITE(Geometry, test::AllConfigs);

TYPED_TEST(Geometry, BvhHoldsEveryPrimitiveOnceAndBoundsIt) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const Patch<D, R> patch = test::curved_shape<D, R>();
  const auto& nodes = patch.bvh().nodes();
  const auto& order = patch.bvh().order();
  std::multiset<Index> seen;
  for (const auto& n : nodes)
    for (Index k = n.first; n.count > 0 && k < n.first + n.count; ++k) {
      const Index p = order[k];
      seen.insert(p);
      for (int v = 0; v < D; ++v) {
        const Vec<D, R>& x = patch.vertices()[patch.primitives()[p][v]];
        EXPECT_TRUE((x.array() >= n.lo.array()).all() && (x.array() <= n.hi.array()).all());
      }
    }
  ASSERT_EQ(Index(seen.size()), patch.size());
  for (Index p = 0; p < patch.size(); ++p) EXPECT_EQ(seen.count(p), 1u);
  const int balanced = int(std::ceil(std::log2(double(patch.size()) / 4.0))) + 1;
  EXPECT_LE(patch.bvh().depth(), balanced + 1);
  EXPECT_GT(nodes.size(), 8u);  // a real tree, not one leaf
}

TYPED_TEST(Geometry, ClosestPointEqualsBruteForce) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  std::mt19937 rng(11);
  for (const Patch<D, R>& patch : shapes<D, R>()) {
    for (int q = 0; q < 3000; ++q) {
      const Vec<D, R> x = test::uniform_point<D, R>(rng, -2.0, 2.0);
      const ClosestPoint<D, R> a = closest_point(patch, x);
      const ClosestPoint<D, R> b = closest_point_brute_force(patch, x);
      ASSERT_TRUE(a.found() && b.found());
      // The same primitive even on ties (a vertex shared by two primitives goes to the lower id):
      // the BVH prunes a box only when it is farther than the best by more than round-off.
      ASSERT_EQ(a.primitive, b.primitive) << patch.name() << " query " << q;
      EXPECT_EQ(a.feature, b.feature);
      EXPECT_NEAR(a.distance, b.distance, test::tight_tol<R>());
      EXPECT_LE((a.point - b.point).norm(), test::tight_tol<R>());
      EXPECT_LE((a.normal - b.normal).norm(), test::tight_tol<R>());
      EXPECT_NEAR((a.point - x).norm(), a.distance, 4 * test::tight_tol<R>());
      EXPECT_NEAR(a.normal.norm(), 1.0, test::tight_tol<R>());
    }
    // Queries on the patch itself: at every vertex and edge midpoint the distance is 0.
    for (const auto& t : patch.primitives())
      for (int k = 0; k < D; ++k) {
        const Vec<D, R> v = patch.vertices()[t[k]];
        const Vec<D, R> m = R(0.5) * (v + patch.vertices()[t[(k + 1) % D]]);
        const ClosestPoint<D, R> cv = closest_point(patch, v), cm = closest_point(patch, m);
        EXPECT_EQ(cv.primitive, closest_point_brute_force(patch, v).primitive);
        EXPECT_LE(cv.distance, test::tight_tol<R>());  // 0 up to FMA contraction
        EXPECT_LE(cm.distance, test::tight_tol<R>());
        EXPECT_EQ(cm.primitive, closest_point_brute_force(patch, m).primitive);
      }
  }
}

TYPED_TEST(Geometry, RadiusLimitedQueryFindsExactlyThePrimitivesWithinTheRadius) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  std::mt19937 rng(12);
  const R radius = R(0.3);
  for (const Patch<D, R>& patch : shapes<D, R>()) {
    int found = 0, missed = 0;
    for (int q = 0; q < 2000; ++q) {
      const Vec<D, R> x = test::uniform_point<D, R>(rng, -1.5, 1.5);
      const ClosestPoint<D, R> ref = closest_point_brute_force(patch, x);
      const ClosestPoint<D, R> a = closest_point(patch, x, radius);
      if (ref.distance < radius - 1e-4) {
        ASSERT_TRUE(a.found());
        EXPECT_NEAR(a.distance, ref.distance, test::tight_tol<R>());
        ++found;
      } else if (ref.distance > radius + 1e-4) {
        EXPECT_FALSE(a.found());
        EXPECT_EQ(a.primitive, -1);
        ++missed;
      }
    }
    EXPECT_GT(found, 200);
    EXPECT_GT(missed, 200);
  }
}

TYPED_TEST(Geometry, BatchedQueriesEqualSingleQueriesForAnyThreadCount) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  const Patch<D, R> patch = test::curved_shape<D, R>();
  std::mt19937 rng(13);
  std::vector<Vec<D, R>> x(6000);
  for (auto& p : x) p = test::uniform_point<D, R>(rng, -1.5, 1.5);
  for (R radius : {std::numeric_limits<R>::infinity(), R(0.2)}) {
    std::vector<ClosestPoint<D, R>> out[2];
    for (int t : {1, 2}) {
      set_openmp_threads(t);
      out[t - 1].resize(x.size());
      closest_points<D, R>(patch, {x.data(), Index(x.size())}, {out[t - 1].data(), Index(x.size())}, radius,
                           ClosestPointEngine::portable);
    }
    set_openmp_threads(2);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const ClosestPoint<D, R> s = closest_point(patch, x[i], radius);
      for (const auto& o : out) {
        ASSERT_EQ(o[i].primitive, s.primitive);
        ASSERT_EQ(o[i].distance, s.distance);
        ASSERT_EQ(o[i].point, s.point);
      }
    }
  }
  std::vector<ClosestPoint<D, R>> small(3);
  EXPECT_THROW((closest_points<D, R>(patch, {x.data(), 4}, {small.data(), 3})), std::invalid_argument);
}

TYPED_TEST(Geometry, OutwardNormalsAndPseudoNormalsOfTheUnitBox) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  using V = Vec<D, R>;
  const Patch<D, R> box = unit_box<D, R>();
  const double tol = test::tight_tol<R>();
  EXPECT_TRUE(box.closed());
  for (Index p = 0; p < box.size(); ++p) {  // every face normal points away from the centre
    V centroid = V::Zero();
    for (int k = 0; k < D; ++k) centroid += box.vertices()[box.primitives()[p][k]] / R(D);
    EXPECT_GT(box.face_normals()[p].dot(centroid - V::Constant(R(0.5))), R(0.4));
  }
  // Below the bottom face: interior feature, normal -e_y, positive signed distance.
  V x = V::Constant(R(0.5));
  x[1] = R(-1);
  ClosestPoint<D, R> c = closest_point(box, x);
  V e = V::Zero();
  e[1] = R(-1);
  EXPECT_LE((c.normal - e).norm(), tol);
  EXPECT_NEAR(c.distance, 1.0, tol);
  EXPECT_NEAR(c.signed_distance, 1.0, tol);
  // Inside: the nearest face, negative signed distance.
  x = V::Constant(R(0.5));
  x[1] = R(0.2);
  c = closest_point(box, x);
  EXPECT_LE((c.normal - e).norm(), tol);
  EXPECT_NEAR(c.signed_distance, -0.2, tol);
  // Beyond a corner: vertex feature, the bisector whatever the triangulation (angle weights).
  c = closest_point(box, V::Constant(R(2)));
  EXPECT_EQ(c.feature, Feature::vertex);
  EXPECT_LE((c.normal - V::Constant(R(1 / std::sqrt(double(D))))).norm(), tol);
  EXPECT_LE((c.point - V::Ones()).norm(), tol);
  c = closest_point(box, V::Constant(R(-3)));
  EXPECT_LE((c.normal + V::Constant(R(1 / std::sqrt(double(D))))).norm(), tol);
  if constexpr (D == 3) {
    // Beyond an edge of the box: edge feature, normal (1, 1, 0)/sqrt 2.
    c = closest_point(box, V(R(2), R(2), R(0.3)));
    EXPECT_EQ(c.feature, Feature::edge);
    EXPECT_LE((c.normal - V(R(M_SQRT1_2), R(M_SQRT1_2), R(0))).norm(), tol);
    EXPECT_NEAR(c.signed_distance, std::sqrt(2.0), tol);
    // Above a face's diagonal (an edge between two coplanar triangles): the face normal.
    c = closest_point(box, V(R(0.5), R(0.5), R(2)));
    EXPECT_LE((c.normal - V(R(0), R(0), R(1))).norm(), tol);
  }
}

TEST(Geometry2D, CounterClockwisePolygonHasOutwardSegmentNormals) {
  using V = Vec<2, double>;
  const auto tri = make_polyline<double>("tri", PatchType::solid, {V(0, 0), V(2, 0), V(0, 2)}, true);
  EXPECT_TRUE(tri.closed());
  EXPECT_LE((tri.face_normals()[0] - V(0, -1)).norm(), 1e-15);                    // bottom
  EXPECT_LE((tri.face_normals()[1] - V(1, 1).normalized()).norm(), 1e-15);        // hypotenuse
  EXPECT_LE((tri.face_normals()[2] - V(-1, 0)).norm(), 1e-15);                    // left
  EXPECT_LE((tri.vertex_normals()[0] - V(-1, -1).normalized()).norm(), 1e-15);   // corner bisector
  const auto open = make_polyline<double>("line", PatchType::free_surface, {V(0, 0), V(1, 0), V(1, 1)}, false);
  EXPECT_FALSE(open.closed());
  EXPECT_EQ(open.size(), 2);
  // A closed polyline that repeats its first point gets no zero-length segment.
  const auto repeated = make_polyline<double>("sq", PatchType::solid, {V(0, 0), V(1, 0), V(1, 1), V(0, 0)}, true);
  EXPECT_EQ(repeated.size(), 3);
}

TEST(Geometry3D, QuadAndOpenMeshes) {
  using V = Vec<3, double>;
  const auto q = make_quad<double>("lid", PatchType::free_surface, V(0, 0, 1), V(1, 0, 1), V(1, 1, 1), V(0, 1, 1));
  EXPECT_EQ(q.size(), 2);
  EXPECT_FALSE(q.closed());
  for (const V& n : q.face_normals()) EXPECT_LE((n - V(0, 0, 1)).norm(), 1e-15);
  const ClosestPoint<3, double> c = closest_point(q, V(0.25, 0.5, 0.2));
  EXPECT_NEAR(c.signed_distance, -0.8, 1e-14);
  EXPECT_LE((c.point - V(0.25, 0.5, 1)).norm(), 1e-14);
  // The box without one triangle is not closed.
  const auto box = make_box<3, double>("box", PatchType::solid, V::Zero(), V::Ones());
  std::vector<Index> idx;
  for (Index p = 1; p < box.size(); ++p)
    for (int k = 0; k < 3; ++k) idx.push_back(box.primitives()[p][k]);
  EXPECT_FALSE(make_triangle_mesh<double>("holed", PatchType::solid, box.vertices(), idx).closed());
  EXPECT_TRUE(test::icosphere<double>(2, 1.0).closed());
}

TYPED_TEST(Geometry, RigidTransformMovesPointsAndNormals) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  using V = Vec<D, R>;
  const double tol = 8 * test::tight_tol<R>();
  // An exact case: the unit box turned a quarter about z and moved by t.
  {
    Patch<D, R> box = unit_box<D, R>();
    RigidTransform<D, R> tr;
    tr.rotation.setIdentity();
    tr.rotation(0, 0) = tr.rotation(1, 1) = R(0);
    tr.rotation(0, 1) = R(-1);
    tr.rotation(1, 0) = R(1);
    tr.translation = V::Constant(R(10));
    box.set_transform(tr);
    V x = tr.translation, want_point = tr.translation, want_normal = V::Zero();
    x[0] += R(-0.5), x[1] += R(2);  // body (2, 0.5): beyond the face x_body = 1
    want_point[0] += R(-0.5), want_point[1] += R(1);
    want_normal[1] = R(1);
    if constexpr (D == 3) x[2] += R(0.5), want_point[2] += R(0.5);
    const ClosestPoint<D, R> c = closest_point(box, x);
    EXPECT_NEAR(c.distance, 1.0, tol);
    EXPECT_LE((c.point - want_point).norm(), tol);
    EXPECT_LE((c.normal - want_normal).norm(), tol);
    EXPECT_TRUE(inside(box, V(tr.translation + V::Constant(R(0.01)) - 0.5 * V::Unit(0))));
  }
  // The curved shape under an oblique rotation: world results are R (body results) + t.
  const Patch<D, R> body = test::curved_shape<D, R>();
  Patch<D, R> moved = body;
  RigidTransform<D, R> tr;
  tr.rotation = test::rotation<D, R>(0.7);
  tr.translation = V::LinSpaced(R(-3), R(4));
  moved.set_transform(tr);
  std::mt19937 rng(14);
  for (int q = 0; q < 500; ++q) {
    const V xb = test::uniform_point<D, R>(rng, -1.5, 1.5);
    const V x = tr.to_world(xb);
    const ClosestPoint<D, R> a = closest_point(moved, x), b = closest_point(body, xb);
    EXPECT_NEAR(a.distance, b.distance, tol);
    EXPECT_LE((a.point - tr.to_world(b.point)).norm(), tol);
    if (a.primitive == b.primitive) EXPECT_LE((a.normal - tr.rotation * b.normal).norm(), tol);
    EXPECT_EQ(inside(moved, x), inside(body, xb));
    EXPECT_EQ(segment_crosses(moved, x, V(tr.translation)), segment_crosses(body, xb, V::Zero()));
  }
}

TYPED_TEST(Geometry, InsideByWindingNumberOnTheBoxAndTheCurvedShape) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  using V = Vec<D, R>;
  std::mt19937 rng(15);
  // Box: the exact answer is the coordinates.
  const Patch<D, R> box = unit_box<D, R>();
  Patch<D, R> flipped = box;
  flipped.flip();
  for (int q = 0; q < 2000; ++q) {
    const V x = test::uniform_point<D, R>(rng, -0.5, 1.5);
    const bool want = (x.array() > R(0)).all() && (x.array() < R(1)).all();
    if (closest_point(box, x).distance < 1e-3) continue;
    ASSERT_EQ(inside(box, x), want) << x.transpose();
    EXPECT_NEAR(winding_number(box, x), want ? 1.0 : 0.0, 1e-3);
    EXPECT_NEAR(winding_number(flipped, x), want ? -1.0 : 0.0, 1e-3);
    EXPECT_EQ(inside(flipped, x), want);
  }
  // Curved shape: the sign of the pseudo-normal signed distance (Baerentzen-Aanaes), and for the
  // star an even-odd ray-crossing reference.
  const Patch<D, R> shape = test::curved_shape<D, R>();
  ASSERT_TRUE(shape.closed());
  std::vector<V> x(3000);
  for (auto& p : x) p = test::uniform_point<D, R>(rng, -1.3, 1.3);
  std::vector<R> w(x.size());
  winding_numbers<D, R>(shape, {x.data(), Index(x.size())}, {w.data(), Index(w.size())});
  int in = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const ClosestPoint<D, R> c = closest_point(shape, x[i]);
    if (c.distance < 1e-3) continue;
    const bool is_in = inside(shape, x[i]);
    in += is_in;
    ASSERT_EQ(is_in, c.signed_distance < 0) << x[i].transpose();
    EXPECT_NEAR(w[i], is_in ? 1.0 : 0.0, 1e-3);
    if constexpr (D == 2) {
      bool odd = false;  // ray towards +x
      for (const auto& s : shape.primitives()) {
        const V a = shape.vertices()[s[0]], b = shape.vertices()[s[1]];
        if ((a[1] > x[i][1]) != (b[1] > x[i][1]) &&
            x[i][0] < a[0] + (x[i][1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
          odd = !odd;
      }
      EXPECT_EQ(is_in, odd);
    } else {
      if (x[i].norm() < 0.9) EXPECT_TRUE(is_in);  // the inscribed radius of the 2-level icosphere is > 0.93
      if (x[i].norm() > 1.0) EXPECT_FALSE(is_in);
    }
  }
  EXPECT_GT(in, 300);
}

TYPED_TEST(Geometry, SegmentCrossingEqualsBruteForceAndIsWatertight) {
  constexpr int D = TypeParam::dim;
  using R = typename TypeParam::Real;
  using V = Vec<D, R>;
  std::mt19937 rng(16);
  for (const Patch<D, R>& patch : shapes<D, R>()) {
    int hits = 0;
    for (int q = 0; q < 3000; ++q) {
      const V a = test::uniform_point<D, R>(rng, -1.5, 1.5);
      const V b = a + test::uniform_point<D, R>(rng, -0.4, 0.4);
      const bool c = segment_crosses(patch, a, b);
      ASSERT_EQ(c, segment_crosses_brute_force(patch.view(), a, b));
      hits += c;
      // The same answer as "the ends are on different sides" for segments away from the surface.
      if (closest_point(patch, a).distance > 1e-3 && closest_point(patch, b).distance > 1e-3 &&
          inside(patch, a) != inside(patch, b))
        EXPECT_TRUE(c);
    }
    EXPECT_GT(hits, 100);
  }
  // Rays from the centre exactly through every vertex and edge midpoint of a closed shape must
  // hit it: no lattice edge slips between neighbouring primitives.
  const Patch<D, R> shape = test::curved_shape<D, R>();
  for (const auto& s : shape.primitives())
    for (int k = 0; k < D; ++k) {
      const V v = shape.vertices()[s[k]];
      const V m = R(0.5) * (shape.vertices()[s[k]] + shape.vertices()[s[(k + 1) % D]]);
      EXPECT_TRUE(segment_crosses(shape, V(R(0.01) * v), V(R(2) * v)));
      EXPECT_TRUE(segment_crosses(shape, V(R(0.01) * m), V(R(2) * m)));
    }
  // Axis-aligned segments through the box's edges, corners and face diagonals.
  const Patch<D, R> box = unit_box<D, R>();
  for (int a = 0; a < D; ++a)
    for (double c0 : {0.0, 0.5, 1.0})
      for (double c1 : {0.0, 0.5, 1.0}) {
        V p = V::Constant(R(c0)), q;
        if (D == 3) p[(a + 2) % D] = R(c1);
        p[a] = R(-0.5);
        q = p;
        q[a] = R(0.5);
        EXPECT_TRUE(segment_crosses(box, p, q)) << p.transpose();
      }
  EXPECT_FALSE(segment_crosses(box, V::Constant(R(0.25)), V::Constant(R(0.75))));
}

TEST(GeometryErrors, BadInputIsReportedWithThePatchName) {
  using V2 = Vec<2, double>;
  using V3 = Vec<3, double>;
  std::string e = error_of([] { Patch<2, double>("wall", PatchType::solid, {V2(0, 0), V2(1, 0)}, {{{0, 2}}}); });
  EXPECT_NE(e.find("patch 'wall'"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = error_of([] { make_polyline<double>("wall", PatchType::solid, {V2(0, 0), V2(0, 0), V2(1, 0)}, false); });
  EXPECT_NE(e.find("zero length"), std::string::npos) << e;
  e = error_of([] {
    make_triangle_mesh<double>("hull", PatchType::solid, {V3(0, 0, 0), V3(1, 0, 0), V3(2, 0, 0)}, {0, 1, 2});
  });
  EXPECT_NE(e.find("patch 'hull': triangle 0 (vertices 0, 1, 2) has zero area"), std::string::npos) << e;
  e = error_of([] { make_triangle_mesh<double>("hull", PatchType::solid, {V3(0, 0, 0)}, {0, 0}); });
  EXPECT_NE(e.find("3 vertex ids per triangle"), std::string::npos) << e;
  e = error_of([] { make_polyline<double>("fs", PatchType::free_surface, {V2(0, 0)}, false); });
  EXPECT_NE(e.find("at least 2 points (got 1)"), std::string::npos) << e;
  auto box = make_box<3, double>("tank", PatchType::solid, V3::Zero(), V3::Ones());
  RigidTransform<3, double> t;
  t.rotation(0, 1) = 0.1;
  e = error_of([&] { box.set_transform(t); });
  EXPECT_NE(e.find("patch 'tank': rotation is not orthonormal"), std::string::npos) << e;
  t.rotation.setIdentity();
  t.rotation(2, 2) = -1;
  e = error_of([&] { box.set_transform(t); });
  EXPECT_NE(e.find("reflection"), std::string::npos) << e;
  e = error_of([] { make_box<2, double>("b", PatchType::solid, V2(0, 0), V2(1, 0)); });
  EXPECT_NE(e.find("lo < hi"), std::string::npos) << e;
}

// ---- Embree engine -----------------------------------------------------------------------------------

template <class C>
class GeometryEmbree : public ::testing::Test {};
using Configs3D = ::testing::Types<test::Config<3, float>, test::Config<3, double>>;
TYPED_TEST_SUITE(GeometryEmbree, Configs3D);

TYPED_TEST(GeometryEmbree, AgreesWithThePortableBvh) {
  using R = typename TypeParam::Real;
  using V = Vec<3, R>;
  if (!embree_available()) {
    const auto box = unit_box<3, R>();
    std::vector<V> x(1, V::Zero());
    std::vector<ClosestPoint<3, R>> out(1);
    EXPECT_THROW((closest_points<3, R>(box, {x.data(), 1}, {out.data(), 1}, std::numeric_limits<R>::infinity(),
                                       ClosestPointEngine::embree)),
                 std::invalid_argument);
    GTEST_SKIP() << "built without Embree";
  }
  std::mt19937 rng(17);
  std::vector<Patch<3, R>> patches = shapes<3, R>();
  patches.push_back(test::icosphere<R>(4, 0.7, V(R(0.1), R(0.2), R(0.3))));
  RigidTransform<3, R> tr;
  tr.rotation = test::rotation<3, R>(-1.1);
  tr.translation = V(R(0.5), R(-0.25), R(2));
  Patch<3, R> moved = patches[1];
  moved.set_transform(tr);
  patches.push_back(moved);
  for (const Patch<3, R>& patch : patches) {
    std::vector<V> x(4000);
    for (auto& p : x) p = patch.transform().to_world(test::uniform_point<3, R>(rng, -1.5, 1.5));
    for (R radius : {std::numeric_limits<R>::infinity(), R(0.25)}) {
      std::vector<ClosestPoint<3, R>> a(x.size()), b(x.size());
      closest_points<3, R>(patch, {x.data(), Index(x.size())}, {a.data(), Index(a.size())}, radius,
                           ClosestPointEngine::portable);
      closest_points<3, R>(patch, {x.data(), Index(x.size())}, {b.data(), Index(b.size())}, radius,
                           ClosestPointEngine::embree);
      int found = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        ASSERT_EQ(a[i].found(), b[i].found()) << patch.name() << " query " << i;
        if (!a[i].found()) continue;
        ++found;
        EXPECT_NEAR(a[i].distance, b[i].distance, test::tight_tol<R>());
        EXPECT_LE((a[i].point - b[i].point).norm(), 4 * std::sqrt(test::tight_tol<R>()));
        if (a[i].primitive == b[i].primitive) EXPECT_LE((a[i].normal - b[i].normal).norm(), test::tight_tol<R>());
      }
      EXPECT_GT(found, 500);
    }
  }
  // 2D patches have no Embree path.
  const auto square = unit_box<2, R>();
  std::vector<Vec<2, R>> x2(1, Vec<2, R>::Zero());
  std::vector<ClosestPoint<2, R>> out2(1);
  EXPECT_THROW((closest_points<2, R>(square, {x2.data(), 1}, {out2.data(), 1}, std::numeric_limits<R>::infinity(),
                                     ClosestPointEngine::embree)),
               std::invalid_argument);
}

}  // namespace gw
