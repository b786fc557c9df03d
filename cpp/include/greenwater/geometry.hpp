// Boundary geometry: patches of segments (2D) or triangles (3D) and the queries the solver makes
// of them (thesis §3.4.2 boundary points, §4.2.1 simulation set-up, §4.2.3 operations with
// boundaries).
//
// A Patch is one boundary surface: a wall, a tank, a body's hull, or a free-surface shape used
// only to bound the initial flood fill. Its vertices and primitives are stored in body
// coordinates with a rigid transform to the world, and a BVH (bvh.hpp) over the primitives is
// built once: moving a body only changes its transform.
//
// Orientation conventions (see kernels/patch_queries.hpp for the normals):
//   2D  a segment a -> b has the normal (t_y, -t_x)/|t|, t = b - a: a closed polygon listed
//       counter-clockwise has outward normals.
//   3D  a triangle (a, b, c) has the right-hand normal (b - a) x (c - a)/|...|: triangles
//       listed counter-clockwise as seen from outside have outward normals.
// make_box() produces outward normals; flip() reverses a patch (e.g. a tank whose normals
// should point into the fluid).
//
// Meshes are used as given: vertices shared by several primitives must be one vertex (weld an
// STL triangle soup before building the patch), or edges and vertices get one-sided
// pseudo-normals and the patch does not count as closed.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "greenwater/bvh.hpp"
#include "greenwater/kernels/patch_queries.hpp"
#include "greenwater/rigid_transform.hpp"

namespace gw {

/// What a patch bounds. Solid patches are walls (boundary points are projected onto them, and the
/// flood fill keeps a clearance from them); a free-surface patch only bounds the initial flood
/// fill (thesis §4.2.1: "the free surface shape is used as a boundary surface, which is removed
/// after the fluid is filled").
enum class PatchType : std::uint8_t { solid, free_surface };

const char* to_string(PatchType type);

/// Who answers batched closest-point queries. `portable`: the flat BVH of this library (host
/// and, later, device). `embree`: Intel Embree's point queries (3D, CPU; only when greenwater is
/// built with GREENWATER_WITH_EMBREE, i.e. configured with GREENWATER_ENABLE_EMBREE=AUTO/ON and
/// Embree found). `automatic`: the portable BVH (see closest_points).
enum class ClosestPointEngine : std::uint8_t { automatic, portable, embree };

/// Whether this build can answer closest-point queries with Embree.
bool embree_available();

namespace detail {
struct EmbreeCache;  // Embree scene of a patch, built on first use (geometry.cpp)
}

template <int Dim, class Real>
class Patch {
 public:
  using Point = Vec<Dim, Real>;

  /// A patch of `primitives` (vertex ids into `vertices`, body coordinates). Throws
  /// std::invalid_argument, naming the patch, for ids out of range, repeated vertices in a
  /// primitive, zero-length segments or zero-area triangles, and non-finite coordinates.
  Patch(std::string name, PatchType type, std::vector<Point> vertices, std::vector<Simplex<Dim>> primitives);

  const std::string& name() const { return name_; }
  PatchType type() const { return type_; }
  Index size() const { return static_cast<Index>(primitives_.size()); }
  const std::vector<Point>& vertices() const { return vertices_; }
  const std::vector<Simplex<Dim>>& primitives() const { return primitives_; }
  const std::vector<Point>& face_normals() const { return face_normals_; }
  /// 3D: the pseudo-normal of edge k of triangle p at [3 p + k]; empty in 2D.
  const std::vector<Point>& edge_normals() const { return edge_normals_; }
  const std::vector<Point>& vertex_normals() const { return vertex_normals_; }
  const Bvh<Dim, Real>& bvh() const { return bvh_; }

  /// Whether the patch bounds a region: every vertex has as many segments leaving as entering
  /// (2D), every edge is used as often in each direction (3D). Then the winding number is an
  /// integer away from the patch and inside() is exact.
  bool closed() const { return closed_; }

  const RigidTransform<Dim, Real>& transform() const { return transform_; }
  /// Places the patch in the world. Throws std::invalid_argument unless the rotation is
  /// orthonormal with determinant +1 and everything is finite.
  void set_transform(const RigidTransform<Dim, Real>& transform);

  /// Reverses the orientation of every primitive: normals point the other way.
  void flip();

  /// The view kernels work on; valid while the patch lives and is not modified.
  PatchView<Dim, Real> view() const;

  /// The Embree scene of the patch, built on first use (thread-safe). 3D builds with Embree only.
  const detail::EmbreeCache& embree() const;

 private:
  void prepare();  // validates, computes normals, closedness and the BVH

  std::string name_;
  PatchType type_;
  std::vector<Point> vertices_;
  std::vector<Simplex<Dim>> primitives_;
  std::vector<Point> face_normals_, edge_normals_, vertex_normals_;
  bool closed_ = false;
  Bvh<Dim, Real> bvh_;
  RigidTransform<Dim, Real> transform_;
  std::shared_ptr<detail::EmbreeCache> embree_;  // shared by copies: the geometry is the same
};

// ---- building patches ----------------------------------------------------------------------------

/// Segments p0 -> p1 -> ... -> p(n-1), and p(n-1) -> p0 when `closed` (a repeated first point
/// at the end of a closed polyline is dropped).
template <class Real>
Patch<2, Real> make_polyline(std::string name, PatchType type, std::vector<Vec<2, Real>> points, bool closed);

/// Triangles from a vertex array and a flat index array, three ids per triangle.
template <class Real>
Patch<3, Real> make_triangle_mesh(std::string name, PatchType type, std::vector<Vec<3, Real>> vertices,
                                  const std::vector<Index>& indices);

/// The quadrilateral a, b, c, d as triangles (a, b, c), (a, c, d): normal by the right-hand rule
/// of a -> b -> c.
template <class Real>
Patch<3, Real> make_quad(std::string name, PatchType type, const Vec<3, Real>& a, const Vec<3, Real>& b,
                         const Vec<3, Real>& c, const Vec<3, Real>& d);

/// The axis-aligned box [lo, hi] with outward normals: 4 segments (2D, counter-clockwise) or 12
/// triangles (3D).
template <int Dim, class Real>
Patch<Dim, Real> make_box(std::string name, PatchType type, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi);

// ---- queries (host) --------------------------------------------------------------------------------

/// Nearest point of the patch to the world location x, its outward (pseudo-)normal, distance and
/// primitive; only primitives within max_distance count (result.found() is false if none is).
template <int Dim, class Real>
ClosestPoint<Dim, Real> closest_point(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& x,
                                      Real max_distance = std::numeric_limits<Real>::infinity());

/// The same by a loop over all primitives: the reference of the tests.
template <int Dim, class Real>
ClosestPoint<Dim, Real> closest_point_brute_force(const Patch<Dim, Real>& patch,
                                                  const typename Patch<Dim, Real>::Point& x,
                                                  Real max_distance = std::numeric_limits<Real>::infinity());

/// out[i] = closest_point(patch, x[i], max_distance), in parallel; a finite max_distance is the
/// radius-limited query used to project near-wall points. `automatic` is the portable BVH: on
/// icospheres of 320 to 330k triangles it answered unlimited queries as fast as Embree and
/// radius-limited ones within a factor 1.3, and it is the path the GPU backend will share.
/// Both engines return the same points (same distances, pseudo-normals and tie rule).
template <int Dim, class Real>
void closest_points(const Patch<Dim, Real>& patch, Span<const Vec<Dim, Real>> x, Span<ClosestPoint<Dim, Real>> out,
                    Real max_distance = std::numeric_limits<Real>::infinity(),
                    ClosestPointEngine engine = ClosestPointEngine::automatic);

/// Whether the closed segment [a, b] (world coordinates) touches the patch.
template <int Dim, class Real>
bool segment_crosses(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& a,
                     const typename Patch<Dim, Real>::Point& b);

/// Generalised winding number of the patch around x (kernels/patch_queries.hpp).
template <int Dim, class Real>
Real winding_number(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& x);

/// out[i] = winding_number(patch, x[i]), in parallel.
template <int Dim, class Real>
void winding_numbers(const Patch<Dim, Real>& patch, Span<const Vec<Dim, Real>> x, Span<Real> out);

/// Inside/outside of a closed patch: |winding number| >= 1/2, whichever way the patch is
/// oriented. Robust to round-off and to points near edges and vertices, where ray casting is
/// fragile; points on the patch itself may go either way. For an open patch the answer is that
/// of the generalised winding number (sensible for small holes, meaningless for a sheet).
template <int Dim, class Real>
bool inside(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& x);

}  // namespace gw
