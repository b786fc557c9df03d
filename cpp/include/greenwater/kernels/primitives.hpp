// Queries against one boundary primitive (thesis §3.4.2, §4.2.3): segments in 2D, triangles in
// 3D. Closest point with the Voronoi feature it lies on, closed segment-primitive intersection
// tests for the flood fill (§4.2.1), and the signed angle / solid angle a primitive subtends,
// summed into generalised winding numbers.
//
// The intersection tests are conservative and watertight: a lattice edge that passes within
// round-off of a primitive's boundary counts as touching it, and the orientation of the query
// segment against a shared vertex (2D) or a shared edge (3D, vertices taken in increasing id
// order) is computed from the same operands for every primitive that shares it, so a segment
// through a closed curve or surface cannot slip between two neighbouring primitives.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "greenwater/config.hpp"
#include "greenwater/types.hpp"

namespace gw {

/// Vertex ids of one primitive: 2 (a segment) in 2D, 3 (a triangle) in 3D.
template <int Dim>
struct Simplex {
  Index v[Dim];
  GW_HOST_DEVICE Index operator[](int k) const { return v[k]; }
  GW_HOST_DEVICE Index& operator[](int k) { return v[k]; }
};

/// Which part of a primitive a closest point lies on.
enum class Feature : std::uint8_t {
  interior = 0,  // inside the segment (2D) or the triangle (3D)
  edge = 1,      // on an edge of a triangle (3D only); local = k for the edge v[k] -> v[(k + 1) % 3]
  vertex = 2,    // on vertex v[local]
};

template <int Dim, class Real>
struct PrimitivePoint {
  Vec<Dim, Real> point = Vec<Dim, Real>::Zero();  // closest point, same frame as the query
  Real distance2 = Real(0);
  Feature feature = Feature::interior;
  int local = 0;  // vertex or edge number within the primitive (unused for the interior)
};

/// Closest point to x on the segment [a, b].
template <class Real>
GW_HOST_DEVICE inline PrimitivePoint<2, Real> closest_on_segment(const Vec<2, Real>& a, const Vec<2, Real>& b,
                                                                 const Vec<2, Real>& x) {
  const Vec<2, Real> ab = b - a;
  const Real t = (x - a).dot(ab);
  const Real len2 = ab.squaredNorm();
  PrimitivePoint<2, Real> r;
  if (t <= Real(0)) {
    r.point = a, r.feature = Feature::vertex, r.local = 0;
  } else if (t >= len2) {
    r.point = b, r.feature = Feature::vertex, r.local = 1;
  } else {
    r.point = a + (t / len2) * ab, r.feature = Feature::interior, r.local = 0;
  }
  r.distance2 = (x - r.point).squaredNorm();
  return r;
}

/// Closest point to x on the triangle (a, b, c), by its Voronoi regions (Ericson, Real-Time
/// Collision Detection, §5.1.5). Requires a non-degenerate triangle.
template <class Real>
GW_HOST_DEVICE inline PrimitivePoint<3, Real> closest_on_triangle(const Vec<3, Real>& a, const Vec<3, Real>& b,
                                                                  const Vec<3, Real>& c, const Vec<3, Real>& x) {
  PrimitivePoint<3, Real> r;
  const Vec<3, Real> ab = b - a, ac = c - a, ap = x - a;
  const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= Real(0) && d2 <= Real(0)) {
    r.point = a, r.feature = Feature::vertex, r.local = 0;
  } else {
    const Vec<3, Real> bp = x - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    const Vec<3, Real> cp = x - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    const Real vc = d1 * d4 - d3 * d2;
    const Real vb = d5 * d2 - d1 * d6;
    const Real va = d3 * d6 - d5 * d4;
    // Ericson's order: vertex a, vertex b, edge ab, vertex c, edge ca, edge bc, interior.
    if (d3 >= Real(0) && d4 <= d3) {
      r.point = b, r.feature = Feature::vertex, r.local = 1;
    } else if (vc <= Real(0) && d1 >= Real(0) && d3 <= Real(0)) {
      r.point = a + (d1 / (d1 - d3)) * ab, r.feature = Feature::edge, r.local = 0;
    } else if (d6 >= Real(0) && d5 <= d6) {
      r.point = c, r.feature = Feature::vertex, r.local = 2;
    } else if (vb <= Real(0) && d2 >= Real(0) && d6 <= Real(0)) {
      r.point = a + (d2 / (d2 - d6)) * ac, r.feature = Feature::edge, r.local = 2;
    } else if (va <= Real(0) && d4 - d3 >= Real(0) && d5 - d6 >= Real(0)) {
      r.point = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), r.feature = Feature::edge, r.local = 1;
    } else {
      const Real inv = Real(1) / (va + vb + vc);
      r.point = a + (vb * inv) * ab + (vc * inv) * ac, r.feature = Feature::interior, r.local = 0;
    }
  }
  r.distance2 = (x - r.point).squaredNorm();
  return r;
}

namespace detail {

/// a x b (Eigen's cross() lives in Eigen/Geometry, which kernels need not pull in).
template <class Real>
GW_HOST_DEVICE inline Vec<3, Real> cross(const Vec<3, Real>& a, const Vec<3, Real>& b) {
  return Vec<3, Real>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

/// Half-width of the band around 0 inside which a floating-point orientation is treated as 0:
/// a few units of round-off of the products that form it.
template <class Real>
GW_HOST_DEVICE inline Real orientation_band(Real permanent) {
  return Real(8) * std::numeric_limits<Real>::epsilon() * permanent;
}

/// Sign of the 2D orientation (q - p) x (r - p): +1 (r left of p->q), -1, or 0 within round-off.
template <class Real>
GW_HOST_DEVICE inline int orient2d(const Vec<2, Real>& p, const Vec<2, Real>& q, const Vec<2, Real>& r) {
  const Real ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
  const Real l = ax * by, m = ay * bx;
  const Real det = l - m;
  const Real band = orientation_band(std::abs(l) + std::abs(m));
  return det > band ? 1 : (det < -band ? -1 : 0);
}

/// Sign of (d - a) . ((b - a) x (c - a)) (+1: d on the side of the right-hand normal of a, b, c).
template <class Real>
GW_HOST_DEVICE inline int orient3d(const Vec<3, Real>& a, const Vec<3, Real>& b, const Vec<3, Real>& c,
                                   const Vec<3, Real>& d) {
  const Vec<3, Real> u = b - a, v = c - a, w = d - a;
  const Real c0l = u[1] * v[2], c0m = u[2] * v[1];
  const Real c1l = u[2] * v[0], c1m = u[0] * v[2];
  const Real c2l = u[0] * v[1], c2m = u[1] * v[0];
  const Real det = w[0] * (c0l - c0m) + w[1] * (c1l - c1m) + w[2] * (c2l - c2m);
  const Real permanent = std::abs(w[0]) * (std::abs(c0l) + std::abs(c0m)) +
                         std::abs(w[1]) * (std::abs(c1l) + std::abs(c1m)) +
                         std::abs(w[2]) * (std::abs(c2l) + std::abs(c2m));
  const Real band = orientation_band(permanent);
  return det > band ? 1 : (det < -band ? -1 : 0);
}

/// Closed test of the 2D segments [p, q] and [a, b]; orientations of a and b against p->q are
/// the shared-vertex (watertight) part.
template <class Real>
GW_HOST_DEVICE inline bool segments_meet_2d(const Vec<2, Real>& p, const Vec<2, Real>& q, const Vec<2, Real>& a,
                                            const Vec<2, Real>& b) {
  const int sa = orient2d(p, q, a), sb = orient2d(p, q, b);
  if (sa * sb > 0) return false;  // a and b strictly on one side of the line p-q
  if (sa == 0 && sb == 0) {
    // collinear: do the closed intervals overlap along the dominant direction?
    const int k = std::abs(q[0] - p[0]) + std::abs(b[0] - a[0]) >= std::abs(q[1] - p[1]) + std::abs(b[1] - a[1]) ? 0 : 1;
    const Real plo = p[k] < q[k] ? p[k] : q[k], phi = p[k] < q[k] ? q[k] : p[k];
    const Real alo = a[k] < b[k] ? a[k] : b[k], ahi = a[k] < b[k] ? b[k] : a[k];
    return !(phi < alo || ahi < plo);
  }
  const int sp = orient2d(a, b, p), sq = orient2d(a, b, q);
  return sp * sq <= 0;
}

/// Closed 2D test: is x inside or on the triangle (a, b, c) (either orientation)?
template <class Real>
GW_HOST_DEVICE inline bool in_triangle_2d(const Vec<2, Real>& a, const Vec<2, Real>& b, const Vec<2, Real>& c,
                                          const Vec<2, Real>& x) {
  const int s0 = orient2d(a, b, x), s1 = orient2d(b, c, x), s2 = orient2d(c, a, x);
  const bool neg = s0 < 0 || s1 < 0 || s2 < 0, pos = s0 > 0 || s1 > 0 || s2 > 0;
  return !(neg && pos);
}

}  // namespace detail

/// Closed test: does the segment [p, q] touch the segment [a, b]?
template <class Real>
GW_HOST_DEVICE inline bool segment_meets_primitive(const Vec<2, Real>& p, const Vec<2, Real>& q, const Vec<2, Real>* v,
                                                   const Simplex<2>&) {
  return detail::segments_meet_2d(p, q, v[0], v[1]);
}

/// Closed, watertight test: does the segment [p, q] touch the triangle v[0], v[1], v[2] (vertex
/// ids id)? The orientation of p->q against each edge is computed with the edge's vertices in
/// increasing id order, so two triangles sharing the edge see exactly opposite values.
template <class Real>
GW_HOST_DEVICE inline bool segment_meets_primitive(const Vec<3, Real>& p, const Vec<3, Real>& q, const Vec<3, Real>* v,
                                                   const Simplex<3>& id) {
  const int sp = detail::orient3d(v[0], v[1], v[2], p), sq = detail::orient3d(v[0], v[1], v[2], q);
  if (sp * sq > 0) return false;  // both ends strictly on one side of the plane
  if (sp == 0 && sq == 0) {
    // Coplanar: project onto the coordinate plane most nearly parallel to the triangle.
    const Vec<3, Real> n = detail::cross<Real>(v[1] - v[0], v[2] - v[0]);
    int drop = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) > std::abs(n[drop])) drop = k;
    const int i0 = drop == 0 ? 1 : 0, i1 = drop == 2 ? 1 : 2;
    const Vec<2, Real> p2(p[i0], p[i1]), q2(q[i0], q[i1]);
    const Vec<2, Real> a(v[0][i0], v[0][i1]), b(v[1][i0], v[1][i1]), c(v[2][i0], v[2][i1]);
    return detail::in_triangle_2d(a, b, c, p2) || detail::in_triangle_2d(a, b, c, q2) ||
           detail::segments_meet_2d(p2, q2, a, b) || detail::segments_meet_2d(p2, q2, b, c) ||
           detail::segments_meet_2d(p2, q2, c, a);
  }
  // The line p-q passes through the closed triangle iff its orientations against the three
  // edges do not take both signs.
  bool pos = false, neg = false;
  for (int k = 0; k < 3; ++k) {
    const int k1 = k == 2 ? 0 : k + 1;
    const bool in_order = id[k] < id[k1];
    const int s = detail::orient3d(p, q, in_order ? v[k] : v[k1], in_order ? v[k1] : v[k]);
    const int signed_s = in_order ? s : -s;
    pos = pos || signed_s > 0;
    neg = neg || signed_s < 0;
  }
  return !(pos && neg);
}

/// Signed angle subtended at x by the segment a -> b (positive counter-clockwise); summed over a
/// closed curve and divided by 2 pi it is the winding number of the curve around x.
template <class Real>
GW_HOST_DEVICE inline Real subtended_measure(const Vec<2, Real>* v, const Vec<2, Real>& x) {
  const Vec<2, Real> a = v[0] - x, b = v[1] - x;
  return std::atan2(a[0] * b[1] - a[1] * b[0], a.dot(b));
}

/// Signed solid angle subtended at x by the triangle (a, b, c) (Van Oosterom & Strackee, 1983):
/// tan(Omega / 2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|), positive when x
/// lies behind the triangle's right-hand normal; summed over a closed surface and divided by
/// 4 pi it is the generalised winding number (Jacobson et al., 2013).
template <class Real>
GW_HOST_DEVICE inline Real subtended_measure(const Vec<3, Real>* v, const Vec<3, Real>& x) {
  const Vec<3, Real> a = v[0] - x, b = v[1] - x, c = v[2] - x;
  const Real la = a.norm(), lb = b.norm(), lc = c.norm();
  const Real det = a.dot(detail::cross(b, c));
  const Real den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return Real(2) * std::atan2(det, den);
}

/// The full measure of the unit sphere in Dim dimensions: 2 pi (angles) or 4 pi (solid angles).
template <int Dim, class Real>
GW_HOST_DEVICE inline Real full_measure() {
  return Real(Dim == 2 ? 6.283185307179586476925 : 12.566370614359172953850);
}

}  // namespace gw
