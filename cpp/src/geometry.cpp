// Boundary patches (thesis §3.4.2, §4.2.3): validation, normals and pseudo-normals,
// closedness, the BVH, builders and host queries; see geometry.hpp.
#include "greenwater/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "embree_scene.hpp"
#include "greenwater/parallel.hpp"

namespace gw {

const char* to_string(PatchType type) { return type == PatchType::solid ? "solid" : "free_surface"; }

bool embree_available() {
#ifdef GREENWATER_HAVE_EMBREE
  return true;
#else
  return false;
#endif
}

namespace {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;

std::invalid_argument patch_error(const std::string& name, const std::string& what) {
  return std::invalid_argument("patch '" + name + "': " + what);
}

/// Face normal in double precision: 2D (t_y, -t_x), 3D (b - a) x (c - a); not normalised.
template <int Dim, class Real>
Eigen::Matrix<double, Dim, 1> raw_normal(const std::vector<Vec<Dim, Real>>& v, const Simplex<Dim>& s) {
  if constexpr (Dim == 2) {
    const Vec2d t = v[s[1]].template cast<double>() - v[s[0]].template cast<double>();
    return Vec2d(t[1], -t[0]);
  } else {
    const Vec3d a = v[s[0]].template cast<double>();
    return (v[s[1]].template cast<double>() - a).cross(v[s[2]].template cast<double>() - a);
  }
}

/// An undirected edge (lo < hi), the primitive slot it came from and its direction.
struct EdgeUse {
  Index lo, hi;
  Index slot;     // 3 * triangle + k (3D) or segment (2D)
  int direction;  // +1 if listed lo -> hi
};

std::vector<EdgeUse> sorted_edge_uses(const std::vector<Simplex<3>>& t) {
  std::vector<EdgeUse> e;
  e.reserve(3 * t.size());
  for (std::size_t p = 0; p < t.size(); ++p)
    for (int k = 0; k < 3; ++k) {
      const Index a = t[p][k], b = t[p][k == 2 ? 0 : k + 1];
      e.push_back({std::min(a, b), std::max(a, b), static_cast<Index>(3 * p + k), a < b ? 1 : -1});
    }
  std::sort(e.begin(), e.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.slot < y.slot);
  });
  return e;
}

template <int Dim>
Eigen::Matrix<double, Dim, 1> normalised_or_zero(const Eigen::Matrix<double, Dim, 1>& n, double weight) {
  const double len = n.norm();
  return len > 1e-12 * weight ? Eigen::Matrix<double, Dim, 1>(n / len) : Eigen::Matrix<double, Dim, 1>::Zero();
}

template <class Real>
double orthonormality_tolerance() {
  return 10.0 * std::sqrt(double(std::numeric_limits<Real>::epsilon()));
}

}  // namespace

// ---- Patch -------------------------------------------------------------------------------------

template <int Dim, class Real>
Patch<Dim, Real>::Patch(std::string name, PatchType type, std::vector<Point> vertices,
                        std::vector<Simplex<Dim>> primitives)
    : name_(std::move(name)), type_(type), vertices_(std::move(vertices)), primitives_(std::move(primitives)) {
  prepare();
}

template <int Dim, class Real>
void Patch<Dim, Real>::prepare() {
  const char* prim = Dim == 2 ? "segment" : "triangle";
  if (primitives_.empty()) throw patch_error(name_, std::string("has no ") + prim + "s");
  const Index nv = static_cast<Index>(vertices_.size());
  for (Index i = 0; i < nv; ++i)
    if (!vertices_[i].allFinite()) throw patch_error(name_, "vertex " + std::to_string(i) + " is not finite");

  // Validation and face normals (eq. conventions in geometry.hpp).
  const Index np = size();
  face_normals_.resize(static_cast<std::size_t>(np));
  std::vector<Point> lo(static_cast<std::size_t>(np)), hi(static_cast<std::size_t>(np));
  for (Index p = 0; p < np; ++p) {
    const Simplex<Dim>& s = primitives_[p];
    std::ostringstream ids;
    for (int k = 0; k < Dim; ++k) ids << (k ? ", " : "") << s[k];
    for (int k = 0; k < Dim; ++k) {
      if (s[k] < 0 || s[k] >= nv)
        throw patch_error(name_, std::string(prim) + " " + std::to_string(p) + " (vertices " + ids.str() +
                                     ") refers to a vertex out of range [0, " + std::to_string(nv) + ")");
      for (int l = 0; l < k; ++l)
        if (s[l] == s[k])
          throw patch_error(name_, std::string(prim) + " " + std::to_string(p) + " (vertices " + ids.str() +
                                       ") repeats a vertex");
    }
    const auto n = raw_normal<Dim, Real>(vertices_, s);
    const double len = n.norm();
    const Point nr = (n / len).template cast<Real>();
    if (!(len > 0) || !nr.allFinite() || nr.squaredNorm() == Real(0))
      throw patch_error(name_, std::string(prim) + " " + std::to_string(p) + " (vertices " + ids.str() + ") has zero " +
                                   (Dim == 2 ? "length" : "area") + "; remove degenerate " + prim + "s");
    face_normals_[p] = nr;
    lo[p] = hi[p] = vertices_[s[0]];
    for (int k = 1; k < Dim; ++k) {
      lo[p] = lo[p].cwiseMin(vertices_[s[k]]);
      hi[p] = hi[p].cwiseMax(vertices_[s[k]]);
    }
  }

  // Angle-weighted vertex pseudo-normals (Baerentzen & Aanaes 2005); 2D: equal weights.
  std::vector<Eigen::Matrix<double, Dim, 1>> vn(static_cast<std::size_t>(nv), Eigen::Matrix<double, Dim, 1>::Zero());
  std::vector<double> vw(static_cast<std::size_t>(nv), 0.0);
  for (Index p = 0; p < np; ++p) {
    const Simplex<Dim>& s = primitives_[p];
    const Eigen::Matrix<double, Dim, 1> n = face_normals_[p].template cast<double>();
    for (int k = 0; k < Dim; ++k) {
      double w = 1.0;
      if constexpr (Dim == 3) {
        const Vec3d x = vertices_[s[k]].template cast<double>();
        const Vec3d e1 = vertices_[s[(k + 1) % 3]].template cast<double>() - x;
        const Vec3d e2 = vertices_[s[(k + 2) % 3]].template cast<double>() - x;
        w = std::atan2(e1.cross(e2).norm(), e1.dot(e2));  // the triangle's angle at the vertex
      }
      vn[s[k]] += w * n;
      vw[s[k]] += w;
    }
  }
  vertex_normals_.resize(static_cast<std::size_t>(nv));
  for (Index i = 0; i < nv; ++i) vertex_normals_[i] = normalised_or_zero<Dim>(vn[i], vw[i]).template cast<Real>();

  // Edge pseudo-normals (3D) and closedness.
  closed_ = true;
  if constexpr (Dim == 3) {
    const std::vector<EdgeUse> e = sorted_edge_uses(primitives_);
    edge_normals_.assign(e.size(), Point::Zero());
    for (std::size_t a = 0; a < e.size();) {
      std::size_t b = a;
      Vec3d sum = Vec3d::Zero();
      int balance = 0;
      for (; b < e.size() && e[b].lo == e[a].lo && e[b].hi == e[a].hi; ++b) {
        sum += face_normals_[e[b].slot / 3].template cast<double>();
        balance += e[b].direction;
      }
      closed_ = closed_ && balance == 0;
      const Point n = normalised_or_zero<3>(sum, double(b - a)).template cast<Real>();
      for (std::size_t k = a; k < b; ++k) edge_normals_[e[k].slot] = n;
      a = b;
    }
  } else {
    edge_normals_.clear();
    std::vector<int> balance(static_cast<std::size_t>(nv), 0);  // out-degree minus in-degree
    for (const Simplex<2>& s : primitives_) ++balance[s[0]], --balance[s[1]];
    closed_ = std::all_of(balance.begin(), balance.end(), [](int b) { return b == 0; });
  }

  bvh_ = Bvh<Dim, Real>({lo.data(), np}, {hi.data(), np});
  embree_ = std::make_shared<detail::EmbreeCache>();
}

template <int Dim, class Real>
void Patch<Dim, Real>::set_transform(const RigidTransform<Dim, Real>& transform) {
  if (!transform.rotation.allFinite() || !transform.translation.allFinite())
    throw patch_error(name_, "transform is not finite");
  const Eigen::Matrix<double, Dim, Dim> r = transform.rotation.template cast<double>();
  const double err = (r.transpose() * r - Eigen::Matrix<double, Dim, Dim>::Identity()).cwiseAbs().maxCoeff();
  const double tol = orthonormality_tolerance<Real>();
  if (err > tol) {
    std::ostringstream msg;
    msg << "rotation is not orthonormal (max |R^T R - I| = " << err << " > " << tol
        << "); pass a proper rotation matrix (e.g. from a unit quaternion or an angle)";
    throw patch_error(name_, msg.str());
  }
  if (r.determinant() < 0)
    throw patch_error(name_, "rotation has determinant -1 (a reflection); mirror the vertices instead and flip() the patch");
  transform_ = transform;
}

template <int Dim, class Real>
void Patch<Dim, Real>::flip() {
  for (Simplex<Dim>& s : primitives_) std::swap(s[0], s[1]);
  prepare();
}

template <int Dim, class Real>
PatchView<Dim, Real> Patch<Dim, Real>::view() const {
  PatchView<Dim, Real> v;
  v.vertices = vertices_.data();
  v.primitives = primitives_.data();
  v.face_normals = face_normals_.data();
  v.edge_normals = edge_normals_.empty() ? nullptr : edge_normals_.data();
  v.vertex_normals = vertex_normals_.data();
  v.primitive_count = size();
  v.bvh = bvh_.view();
  v.transform = transform_;
  return v;
}

template <int Dim, class Real>
const detail::EmbreeCache& Patch<Dim, Real>::embree() const {
#ifdef GREENWATER_HAVE_EMBREE
  if constexpr (Dim == 3) {
    std::call_once(embree_->once, [this] { embree_->scene = detail::make_embree_scene(*this); });
    return *embree_;
  }
#endif
  throw std::logic_error("patch '" + name_ + "': no Embree scene (" +
                         (Dim == 2 ? std::string("Embree point queries are 3D only")
                                   : std::string("greenwater was built without Embree")) +
                         ")");
}

// ---- builders ----------------------------------------------------------------------------------

template <class Real>
Patch<2, Real> make_polyline(std::string name, PatchType type, std::vector<Vec<2, Real>> points, bool closed) {
  if (closed && points.size() > 3 && points.front() == points.back()) points.pop_back();
  const std::size_t need = closed ? 3 : 2;
  if (points.size() < need)
    throw patch_error(name, std::string("a ") + (closed ? "closed" : "open") + " polyline needs at least " +
                                std::to_string(need) + " points (got " + std::to_string(points.size()) + ")");
  const Index n = static_cast<Index>(points.size());
  std::vector<Simplex<2>> s;
  for (Index i = 0; i + 1 < n; ++i) s.push_back({{i, i + 1}});
  if (closed) s.push_back({{n - 1, 0}});
  return Patch<2, Real>(std::move(name), type, std::move(points), std::move(s));
}

template <class Real>
Patch<3, Real> make_triangle_mesh(std::string name, PatchType type, std::vector<Vec<3, Real>> vertices,
                                  const std::vector<Index>& indices) {
  if (indices.size() % 3 != 0)
    throw patch_error(name, "the index array must hold 3 vertex ids per triangle (got " +
                                std::to_string(indices.size()) + " ids)");
  std::vector<Simplex<3>> t(indices.size() / 3);
  for (std::size_t p = 0; p < t.size(); ++p) t[p] = {{indices[3 * p], indices[3 * p + 1], indices[3 * p + 2]}};
  return Patch<3, Real>(std::move(name), type, std::move(vertices), std::move(t));
}

template <class Real>
Patch<3, Real> make_quad(std::string name, PatchType type, const Vec<3, Real>& a, const Vec<3, Real>& b,
                         const Vec<3, Real>& c, const Vec<3, Real>& d) {
  return Patch<3, Real>(std::move(name), type, {a, b, c, d}, {{{0, 1, 2}}, {{0, 2, 3}}});
}

template <int Dim, class Real>
Patch<Dim, Real> make_box(std::string name, PatchType type, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi) {
  for (int k = 0; k < Dim; ++k)
    if (!(lo[k] < hi[k]))
      throw patch_error(name, "box needs lo < hi in every coordinate (axis " + std::to_string(k) + ")");
  if constexpr (Dim == 2) {
    return make_polyline<Real>(std::move(name), type,
                               {lo, Vec<2, Real>(hi[0], lo[1]), hi, Vec<2, Real>(lo[0], hi[1])}, true);
  } else {
    // Vertex id = bx + 2 by + 4 bz, coordinate k from hi if bit k is set.
    std::vector<Vec<3, Real>> v(8);
    for (int i = 0; i < 8; ++i)
      for (int k = 0; k < 3; ++k) v[i][k] = (i >> k) & 1 ? hi[k] : lo[k];
    std::vector<Simplex<3>> t;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        // The face's corners in the cyclic axes (u, w) = (a+1, a+2): counter-clockwise about +e_a,
        // reversed for the low side, so the right-hand normal points out.
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        const int uw[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        Index q[4];
        for (int c = 0; c < 4; ++c) {
          const int cc = side ? c : 3 - c;
          q[c] = static_cast<Index>((side << a) | (uw[cc][0] << u) | (uw[cc][1] << w));
        }
        t.push_back({{q[0], q[1], q[2]}});
        t.push_back({{q[0], q[2], q[3]}});
      }
    return Patch<3, Real>(std::move(name), type, std::move(v), std::move(t));
  }
}

// ---- host queries ------------------------------------------------------------------------------

template <int Dim, class Real>
ClosestPoint<Dim, Real> closest_point(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& x,
                                      Real max_distance) {
  return closest_point(patch.view(), x, max_distance);
}

template <int Dim, class Real>
ClosestPoint<Dim, Real> closest_point_brute_force(const Patch<Dim, Real>& patch,
                                                  const typename Patch<Dim, Real>::Point& x, Real max_distance) {
  return closest_point_brute_force(patch.view(), x, max_distance);
}

template <int Dim, class Real>
void closest_points(const Patch<Dim, Real>& patch, Span<const Vec<Dim, Real>> x, Span<ClosestPoint<Dim, Real>> out,
                    Real max_distance, ClosestPointEngine engine) {
  if (out.size != x.size)
    throw std::invalid_argument("closest_points: " + std::to_string(x.size) + " locations but room for " +
                                std::to_string(out.size) + " results");
  if (engine == ClosestPointEngine::embree) {
    if (!embree_available())
      throw std::invalid_argument(
          "closest_points: greenwater was built without Embree; install it (libembree-dev) and configure with "
          "-DGREENWATER_ENABLE_EMBREE=ON, or use ClosestPointEngine::portable");
    if (Dim != 3)
      throw std::invalid_argument("closest_points: Embree point queries are 3D only; use ClosestPointEngine::portable");
#ifdef GREENWATER_HAVE_EMBREE
    if constexpr (Dim == 3) {
      detail::embree_closest_points(*patch.embree().scene, patch.view(), x, out, max_distance);
      return;
    }
#endif
  }
  parallel_for_dynamic(backend::OpenMP{}, x.size,
                       ClosestPointKernel<Dim, Real>{patch.view(), x.data, out.data, max_distance});
}

template <int Dim, class Real>
bool segment_crosses(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& a,
                     const typename Patch<Dim, Real>::Point& b) {
  return segment_crosses(patch.view(), a, b);
}

template <int Dim, class Real>
Real winding_number(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& x) {
  return winding_number(patch.view(), x);
}

template <int Dim, class Real>
void winding_numbers(const Patch<Dim, Real>& patch, Span<const Vec<Dim, Real>> x, Span<Real> out) {
  if (out.size != x.size)
    throw std::invalid_argument("winding_numbers: " + std::to_string(x.size) + " locations but room for " +
                                std::to_string(out.size) + " results");
  parallel_for(backend::OpenMP{}, x.size, WindingNumberKernel<Dim, Real>{patch.view(), x.data, out.data});
}

template <int Dim, class Real>
bool inside(const Patch<Dim, Real>& patch, const typename Patch<Dim, Real>::Point& x) {
  return std::abs(winding_number(patch.view(), x)) >= Real(0.5);
}

#define GW_INSTANTIATE(D, R)                                                                                      \
  template class Patch<D, R>;                                                                                     \
  template Patch<D, R> make_box<D, R>(std::string, PatchType, const Vec<D, R>&, const Vec<D, R>&);                \
  template ClosestPoint<D, R> closest_point<D, R>(const Patch<D, R>&, const Vec<D, R>&, R);                       \
  template ClosestPoint<D, R> closest_point_brute_force<D, R>(const Patch<D, R>&, const Vec<D, R>&, R);           \
  template void closest_points<D, R>(const Patch<D, R>&, Span<const Vec<D, R>>, Span<ClosestPoint<D, R>>, R,      \
                                     ClosestPointEngine);                                                         \
  template bool segment_crosses<D, R>(const Patch<D, R>&, const Vec<D, R>&, const Vec<D, R>&);                    \
  template R winding_number<D, R>(const Patch<D, R>&, const Vec<D, R>&);                                          \
  template void winding_numbers<D, R>(const Patch<D, R>&, Span<const Vec<D, R>>, Span<R>);                        \
  template bool inside<D, R>(const Patch<D, R>&, const Vec<D, R>&);
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

#define GW_INSTANTIATE_REAL(R)                                                                                    \
  template Patch<2, R> make_polyline<R>(std::string, PatchType, std::vector<Vec<2, R>>, bool);                    \
  template Patch<3, R> make_triangle_mesh<R>(std::string, PatchType, std::vector<Vec<3, R>>,                      \
                                             const std::vector<Index>&);                                          \
  template Patch<3, R> make_quad<R>(std::string, PatchType, const Vec<3, R>&, const Vec<3, R>&, const Vec<3, R>&, \
                                    const Vec<3, R>&);
GW_INSTANTIATE_REAL(float)
GW_INSTANTIATE_REAL(double)
#undef GW_INSTANTIATE_REAL

}  // namespace gw
