// Queries of one boundary patch through its BVH, as GW_HOST_DEVICE functions over flat arrays
// (thesis §3.4.2 projection of near-wall points, §4.2.1 flood fill, §4.2.3 boundary operations):
//   closest_point      nearest point, pseudo-normal and distance (optionally within a radius)
//   segment_crosses    does a segment touch the patch (the flood fill's spreading test)
//   winding_number     generalised winding number (inside/outside of a closed patch)
// Traversals use a fixed-size stack, no recursion, so the same code runs in a CUDA kernel.
//
// Normals. A closest point inside a primitive gets the primitive's normal: for a segment
// a -> b the tangent rotated clockwise, n = (t_y, -t_x) / |t| (outward for a closed
// counter-clockwise polygon); for a triangle (a, b, c) the right-hand normal
// (b - a) x (c - a) / |...| (outward for counter-clockwise triangles seen from outside). A
// closest point on an edge or a vertex gets the angle-weighted pseudo-normal of that feature
// (Baerentzen & Aanaes, IEEE TVCG 11, 2005): the normalised sum of the adjacent face normals,
// each weighted by the face's angle at the vertex (3D vertices); equal weights for edges and
// for 2D vertices. It depends only on the mesh, not on the query, is the bisector at a box's
// edges and corners whatever the triangulation, and the sign of (x - closest) . n tells the
// two sides of a closed, consistently oriented patch apart (their theorem; signed_distance),
// up to round-off for points on the patch.
#pragma once

#include <limits>

#include "greenwater/bvh.hpp"
#include "greenwater/kernels/primitives.hpp"
#include "greenwater/rigid_transform.hpp"

namespace gw {

/// Read-only view of a patch for kernels: body-space geometry, normals, BVH and placement.
template <int Dim, class Real>
struct PatchView {
  const Vec<Dim, Real>* vertices = nullptr;        // body coordinates
  const Simplex<Dim>* primitives = nullptr;        // vertex ids
  const Vec<Dim, Real>* face_normals = nullptr;    // one per primitive, unit
  const Vec<Dim, Real>* edge_normals = nullptr;    // 3D: three per triangle (edge k = v[k] -> v[k+1]); 2D: unused
  const Vec<Dim, Real>* vertex_normals = nullptr;  // one per vertex (0 where undefined)
  Index primitive_count = 0;
  BvhView<Dim, Real> bvh;
  RigidTransform<Dim, Real> transform;
};

/// Result of a closest-point query, in world coordinates.
template <int Dim, class Real>
struct ClosestPoint {
  Vec<Dim, Real> point = Vec<Dim, Real>::Zero();   // the nearest point of the patch
  Vec<Dim, Real> normal = Vec<Dim, Real>::Zero();  // unit outward (pseudo-)normal there
  Real distance = std::numeric_limits<Real>::infinity();         // |x - point|
  Real signed_distance = std::numeric_limits<Real>::infinity();  // +distance if (x - point) . normal >= 0, else -distance
  Index primitive = -1;                                          // -1: nothing within the radius
  Feature feature = Feature::interior;

  GW_HOST_DEVICE bool found() const { return primitive >= 0; }
};

namespace detail {

template <int Dim, class Real>
GW_HOST_DEVICE inline void gather(const PatchView<Dim, Real>& s, Index p, Vec<Dim, Real>* v) {
  const Simplex<Dim> t = s.primitives[p];
  for (int k = 0; k < Dim; ++k) v[k] = s.vertices[t[k]];
}

template <int Dim, class Real>
GW_HOST_DEVICE inline PrimitivePoint<Dim, Real> closest_on_primitive(const PatchView<Dim, Real>& s, Index p,
                                                                     const Vec<Dim, Real>& xb) {
  Vec<Dim, Real> v[Dim];
  gather(s, p, v);
  if constexpr (Dim == 2)
    return closest_on_segment(v[0], v[1], xb);
  else
    return closest_on_triangle(v[0], v[1], v[2], xb);
}

/// Subtrees are pruned only when their box is farther than the best distance by more than
/// round-off: the box distance and a primitive's distance are computed by different operations
/// (and contracted differently into FMAs), and a tie with a lower primitive id must not be lost.
template <class Real>
GW_HOST_DEVICE inline Real prune_bound(Real best_d2) {
  return best_d2 * (Real(1) + Real(16) * std::numeric_limits<Real>::epsilon());
}

/// The ordering of candidates: nearer first, then the lower primitive id (so the BVH, the brute
/// force and Embree agree on ties such as a vertex shared by two primitives).
template <class Real>
GW_HOST_DEVICE inline bool closer(Real d2, Index p, Real best_d2, Index best_p) {
  return d2 < best_d2 || (d2 == best_d2 && (best_p < 0 || p < best_p));
}

}  // namespace detail

/// Turns the nearest body-space point on primitive p into the world-space result.
template <int Dim, class Real>
GW_HOST_DEVICE inline ClosestPoint<Dim, Real> finish_closest_point(const PatchView<Dim, Real>& s,
                                                                   const Vec<Dim, Real>& xb, Index p,
                                                                   const PrimitivePoint<Dim, Real>& c) {
  Vec<Dim, Real> n = s.face_normals[p];
  if (c.feature == Feature::vertex) {
    n = s.vertex_normals[s.primitives[p][c.local]];
  } else if constexpr (Dim == 3) {
    if (c.feature == Feature::edge) n = s.edge_normals[3 * p + c.local];
  }
  if (n.squaredNorm() == Real(0)) n = s.face_normals[p];  // a folded, two-sided sheet: no pseudo-normal
  ClosestPoint<Dim, Real> r;
  r.distance = std::sqrt(c.distance2);
  r.signed_distance = (xb - c.point).dot(n) < Real(0) ? -r.distance : r.distance;
  r.point = s.transform.to_world(c.point);
  r.normal = s.transform.direction_to_world(n);
  r.primitive = p;
  r.feature = c.feature;
  return r;
}

/// Nearest point of the patch to the world location x, among primitives within max_distance
/// (distance <= max_distance; pass infinity for no limit). Depth-first, nearer child first,
/// subtrees pruned by the distance to their boxes.
template <int Dim, class Real>
GW_HOST_DEVICE inline ClosestPoint<Dim, Real> closest_point(const PatchView<Dim, Real>& s, const Vec<Dim, Real>& x,
                                                            Real max_distance) {
  const Vec<Dim, Real> xb = s.transform.to_body(x);
  Real best = max_distance * max_distance;
  Index best_p = -1;
  PrimitivePoint<Dim, Real> best_c{};
  if (s.bvh.node_count > 0 && max_distance >= Real(0)) {
    Index stack[bvh_max_depth + 2];
    Real stack_d2[bvh_max_depth + 2];
    int top = 0;
    const BvhNode<Dim, Real>* nodes = s.bvh.nodes;
    const Real d_root = box_distance2(nodes[0].lo, nodes[0].hi, xb);
    if (d_root <= detail::prune_bound(best)) stack[top] = 0, stack_d2[top++] = d_root;
    while (top > 0) {
      --top;
      if (stack_d2[top] > detail::prune_bound(best)) continue;  // best improved since this node was pushed
      const BvhNode<Dim, Real>& node = nodes[stack[top]];
      if (node.count > 0) {
        for (Index k = node.first; k < node.first + node.count; ++k) {
          const Index p = s.bvh.order[k];
          const PrimitivePoint<Dim, Real> c = detail::closest_on_primitive(s, p, xb);
          if (detail::closer(c.distance2, p, best, best_p)) best = c.distance2, best_p = p, best_c = c;
        }
      } else {
        const Index left = stack[top] + 1, right = node.first;
        const Real dl = box_distance2(nodes[left].lo, nodes[left].hi, xb);
        const Real dr = box_distance2(nodes[right].lo, nodes[right].hi, xb);
        const bool left_near = dl <= dr;
        const Index near = left_near ? left : right, far = left_near ? right : left;
        const Real dn = left_near ? dl : dr, df = left_near ? dr : dl;
        const Real bound = detail::prune_bound(best);
        if (df <= bound) stack[top] = far, stack_d2[top++] = df;  // popped after the near subtree
        if (dn <= bound) stack[top] = near, stack_d2[top++] = dn;
      }
    }
  }
  if (best_p < 0) return ClosestPoint<Dim, Real>{};
  return finish_closest_point(s, xb, best_p, best_c);
}

/// The same query by a loop over every primitive: the reference of the tests.
template <int Dim, class Real>
GW_HOST_DEVICE inline ClosestPoint<Dim, Real> closest_point_brute_force(const PatchView<Dim, Real>& s,
                                                                        const Vec<Dim, Real>& x, Real max_distance) {
  const Vec<Dim, Real> xb = s.transform.to_body(x);
  Real best = max_distance * max_distance;
  Index best_p = -1;
  PrimitivePoint<Dim, Real> best_c{};
  for (Index p = 0; p < s.primitive_count; ++p) {
    const PrimitivePoint<Dim, Real> c = detail::closest_on_primitive(s, p, xb);
    if (detail::closer(c.distance2, p, best, best_p)) best = c.distance2, best_p = p, best_c = c;
  }
  if (best_p < 0) return ClosestPoint<Dim, Real>{};
  return finish_closest_point(s, xb, best_p, best_c);
}

/// Whether the closed segment [a, b] (world coordinates) touches the patch; any-hit traversal
/// of the boxes that overlap the segment's box. Conservative: touching counts.
template <int Dim, class Real>
GW_HOST_DEVICE inline bool segment_crosses(const PatchView<Dim, Real>& s, const Vec<Dim, Real>& a,
                                           const Vec<Dim, Real>& b) {
  if (s.bvh.node_count == 0) return false;
  const Vec<Dim, Real> p = s.transform.to_body(a), q = s.transform.to_body(b);
  const Vec<Dim, Real> lo = p.cwiseMin(q), hi = p.cwiseMax(q);
  const BvhNode<Dim, Real>* nodes = s.bvh.nodes;
  Index stack[bvh_max_depth + 2];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Index ni = stack[--top];
    const BvhNode<Dim, Real>& node = nodes[ni];
    if (!boxes_overlap(node.lo, node.hi, lo, hi)) continue;
    if (node.count > 0) {
      for (Index k = node.first; k < node.first + node.count; ++k) {
        const Index prim = s.bvh.order[k];
        Vec<Dim, Real> v[Dim];
        detail::gather(s, prim, v);
        if (segment_meets_primitive(p, q, v, s.primitives[prim])) return true;
      }
    } else {
      stack[top++] = node.first;
      stack[top++] = ni + 1;
    }
  }
  return false;
}

/// Reference for segment_crosses: every primitive tested.
template <int Dim, class Real>
GW_HOST_DEVICE inline bool segment_crosses_brute_force(const PatchView<Dim, Real>& s, const Vec<Dim, Real>& a,
                                                       const Vec<Dim, Real>& b) {
  const Vec<Dim, Real> p = s.transform.to_body(a), q = s.transform.to_body(b);
  for (Index prim = 0; prim < s.primitive_count; ++prim) {
    Vec<Dim, Real> v[Dim];
    detail::gather(s, prim, v);
    if (segment_meets_primitive(p, q, v, s.primitives[prim])) return true;
  }
  return false;
}

/// Generalised winding number of the patch around x (Jacobson, Kavan & Sorkine-Hornung, 2013):
/// the signed angles (2D) or solid angles (3D) subtended by the primitives, over 2 pi or 4 pi.
/// For a closed patch it is an integer off the surface: 1 inside an outward-oriented patch, -1
/// inside an inward-oriented one, 0 outside; for a nearly closed patch it degrades gracefully.
/// O(primitives) per query.
template <int Dim, class Real>
GW_HOST_DEVICE inline Real winding_number(const PatchView<Dim, Real>& s, const Vec<Dim, Real>& x) {
  const Vec<Dim, Real> xb = s.transform.to_body(x);
  Real sum(0);
  for (Index p = 0; p < s.primitive_count; ++p) {
    Vec<Dim, Real> v[Dim];
    detail::gather(s, p, v);
    sum += subtended_measure(v, xb);
  }
  return sum / full_measure<Dim, Real>();
}

/// Batched closest points: out[i] = closest_point(patch, x[i], max_distance).
template <int Dim, class Real>
struct ClosestPointKernel {
  PatchView<Dim, Real> patch;
  const Vec<Dim, Real>* x;
  ClosestPoint<Dim, Real>* out;
  Real max_distance;
  GW_HOST_DEVICE void operator()(Index i) const { out[i] = closest_point(patch, x[i], max_distance); }
};

/// Batched winding numbers.
template <int Dim, class Real>
struct WindingNumberKernel {
  PatchView<Dim, Real> patch;
  const Vec<Dim, Real>* x;
  Real* out;
  GW_HOST_DEVICE void operator()(Index i) const { out[i] = winding_number(patch, x[i]); }
};

}  // namespace gw
