// Inlets (thesis §3.9.2, inlet.hpp): the far field's velocity and acceleration on the inlet's
// boundary points (step 2 of §4.1), and the fluid points that enter through it. The far field is
// a host function (a wave), so this phase runs on the host.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "greenwater/neighbour_search.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/waves/wave_field.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

namespace {

/// The field's (x, y, z) vector as a Dim-vector of the case (2D: (x, z)).
template <int Dim, class Real>
Vec<Dim, Real> far_field_vector(const waves::Vec3d& v) {
  if constexpr (Dim == 2) return Vec<Dim, Real>(Real(v[0]), Real(v[2]));
  else return Vec<Dim, Real>(Real(v[0]), Real(v[1]), Real(v[2]));
}

/// Unit vectors spanning the plane normal to n.
template <int Dim>
std::vector<Vec<Dim, double>> inlet_tangents(const Vec<Dim, double>& n) {
  if constexpr (Dim == 2) {
    return {Vec<2, double>(-n[1], n[0])};
  } else {
    Vec<3, double> e = Vec<3, double>::Zero();
    int a = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) < std::abs(n[a])) a = k;
    e[a] = 1;
    const Vec<3, double> t1 = n.cross(e).normalized();
    return {t1, n.cross(t1)};
  }
}

}  // namespace

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::add_inlet(Index patch, std::shared_ptr<const waves::WaveField> field,
                                           const Vec<Dim, double>& origin) {
  const std::string what = "inlet on patch " + std::to_string(patch) + ": ";
  if (patch < 0 || patch >= static_cast<Index>(patches_.size())) throw std::invalid_argument(what + "no such patch");
  const auto p = static_cast<std::size_t>(patch);
  if (!walls_[p].inlet) throw std::invalid_argument(what + "the patch is not of type inlet");
  for (const auto& in : inlets_)
    if (in.patch == patch) throw std::invalid_argument(what + "the patch already has a far field");
  if (!body_of_patch_.empty() && body_of_patch_[p] >= 0) throw std::invalid_argument(what + "an inlet cannot move");
  const Patch<Dim, Real>& pt = patches_[p];
  // the plane: every face normal the same (the normals point out of the fluid)
  const Vec<Dim, double> nout = pt.face_normals().at(0).template cast<double>();
  for (const auto& fn : pt.face_normals())
    if ((fn.template cast<double>() - nout).norm() > 1e-6)
      throw std::invalid_argument(what + "the patch must be planar (a straight polyline in 2D, a flat quad or triangles in one plane in 3D)");
  std::vector<Vec<Dim, double>> world;
  for (const auto& v : pt.vertices()) world.push_back(pt.transform().to_world(v).template cast<double>());
  const Vec<Dim, double> plane = world[0];
  Inlet<Dim> in;
  in.patch = patch;
  in.field = std::move(field);
  in.field_origin = origin;
  in.normal = -nout;
  // the lattice's phase: the fluid point nearest the plane, when one is within 1.5 Delta
  const double d = double(delta_);
  std::vector<ClosestPoint<Dim, Real>> c(static_cast<std::size_t>(n_fluid_));
  closest_points(pt, Span<const VecT>{cloud_.position.data(), n_fluid_}, Span<ClosestPoint<Dim, Real>>{c.data(), n_fluid_},
                 Real(1.5) * delta_);
  Index nearest = -1;
  for (Index i = 0; i < n_fluid_; ++i)
    if (c[static_cast<std::size_t>(i)].found() && (nearest < 0 || c[static_cast<std::size_t>(i)].distance < c[static_cast<std::size_t>(nearest)].distance))
      nearest = i;
  const auto ts = inlet_tangents<Dim>(nout);
  Vec<Dim, double> r0 = plane;
  double first = 0.5 * d;  // how far behind the plane the lanes' first candidates are
  if (nearest >= 0) {
    const Vec<Dim, double> x = cloud_.position[nearest].template cast<double>();
    const double inside = (x - plane).dot(in.normal);
    r0 = x - inside * in.normal;
    first = std::min(d, std::max(1e-3 * d, d - inside));
  } else {
    for (const auto& t : ts) r0 += 0.5 * d * t;
  }
  // lattice sites r0 + sum_k i_k Delta t_k on the patch
  std::array<double, 2> lo{0, 0}, hi{0, 0};
  for (std::size_t k = 0; k < ts.size(); ++k) {
    lo[k] = hi[k] = (world[0] - r0).dot(ts[k]);
    for (const auto& w : world) lo[k] = std::min(lo[k], (w - r0).dot(ts[k])), hi[k] = std::max(hi[k], (w - r0).dot(ts[k]));
  }
  const long i0 = long(std::ceil(lo[0] / d - 1e-9)), i1 = long(std::floor(hi[0] / d + 1e-9));
  const long j0 = Dim == 3 ? long(std::ceil(lo[1] / d - 1e-9)) : 0, j1 = Dim == 3 ? long(std::floor(hi[1] / d + 1e-9)) : 0;
  for (long i = i0; i <= i1; ++i)
    for (long j = j0; j <= j1; ++j) {
      Vec<Dim, double> q = r0 + double(i) * d * ts[0];
      if constexpr (Dim == 3) q += double(j) * d * ts[1];
      if (double(closest_point(pt, VecT(q.template cast<Real>())).distance) > 1e-3 * d) continue;  // off the patch
      in.lanes.push_back(q);
      in.behind.push_back(first);
    }
  if (in.lanes.empty()) throw std::invalid_argument(what + "the patch is smaller than one spacing");
  inlets_.push_back(std::move(in));
  return static_cast<Index>(inlets_.size()) - 1;
}

/// Step 2 of §4.1 once dt is known: every inlet boundary point gets the far field's velocity (the
/// Dirichlet condition (2.26)) and acceleration (in the Neumann row (2.30)) at t + dt.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::prescribe_inflow(Real dt) {
  const double t = time_ + double(dt);
  std::vector<const Inlet<Dim>*> of_patch(patches_.size(), nullptr);
  for (const auto& in : inlets_) of_patch[static_cast<std::size_t>(in.patch)] = &in;
  for (Index k = n_fluid_; k < cloud_.size(); ++k) {
    if (cloud_.kind[k] != PointKind::inlet) continue;
    const Inlet<Dim>* in = of_patch[static_cast<std::size_t>(cloud_.patch[k])];
    cloud_.velocity[k] = cloud_.acceleration[k] = VecT::Zero();
    if (!in || !in->field) continue;
    const waves::Vec3d x = waves::at_point<Dim>(cloud_.position[k].template cast<double>() - in->field_origin);
    cloud_.velocity[k] = far_field_vector<Dim, Real>(in->field->velocity(x, t));
    cloud_.acceleration[k] = far_field_vector<Dim, Real>(in->field->acceleration(x, t));
  }
}

/// After the step's advection and clean-up: each lane's candidate moves with the far field's
/// normal velocity at its place and the step's midpoint; one that crossed the plane becomes a
/// fluid point with the far field's velocity, acceleration and pressure at t + dt when it lies
/// below the far field's surface (its cell's centre under eta), at most a spacing above the fluid
/// next to it, and no fluid point is within Delta / 2. Then the ledger (inlet.hpp): while the far
/// field's inflow is a whole point ahead of the points made less those removed, a point is made on
/// the next submerged lane with inflow that has room. The new points are appended to the fluid
/// points.
template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::create_inflow_points(Real dt) {
  const double t = time_ + double(dt), tm = time_ + 0.5 * double(dt);
  const double d = double(delta_), rho = settings_.density, g = double(gravity_.norm());
  std::vector<VecT> x_new, u_new, a_new;
  std::vector<Real> p_new;
  for (auto& in : inlets_) {
    const Patch<Dim, Real>& pt = patches_[static_cast<std::size_t>(in.patch)];
    // the fluid points next to the plane, to keep new points off them
    std::vector<ClosestPoint<Dim, Real>> c(static_cast<std::size_t>(n_fluid_));
    closest_points(pt, Span<const VecT>{cloud_.position.data(), n_fluid_},
                   Span<ClosestPoint<Dim, Real>>{c.data(), n_fluid_}, Real(2) * delta_);
    std::vector<Vec<Dim, double>> near;
    for (Index i = 0; i < n_fluid_; ++i)
      if (c[static_cast<std::size_t>(i)].found()) near.push_back(cloud_.position[i].template cast<double>());
    const std::size_t own = x_new.size();
    auto local = [&](const Vec<Dim, double>& x) { return waves::at_point<Dim>(x - in.field_origin); };
    auto below_surface = [&](const Vec<Dim, double>& x, double when) {
      const double eta = in.field ? in.field->elevation(local(x), when) : 0.0;
      return x[Dim - 1] - in.field_origin[Dim - 1] < eta;
    };
    // Room for a point at x: no fluid or new point within `clearance`, and not more than a spacing
    // above the fluid next to it (where the computed surface lags the far field's, a point made
    // higher would start alone in the air).
    auto room = [&](const Vec<Dim, double>& x, double clearance) {
      const double c2 = clearance * clearance;
      double top = -std::numeric_limits<double>::infinity();
      auto look = [&](const Vec<Dim, double>& y) {
        Vec<Dim, double> across = y - x;
        const bool clear = across.squaredNorm() >= c2;
        across[Dim - 1] = 0;
        if (across.squaredNorm() <= 2.25 * d * d) top = std::max(top, y[Dim - 1]);
        return clear;
      };
      bool ok = true;
      for (const auto& y : near) ok &= look(y);
      for (std::size_t k = own; k < x_new.size(); ++k) ok &= look(x_new[k].template cast<double>());
      return ok && !(std::isfinite(top) && x[Dim - 1] > top + d);
    };
    auto make = [&](const Vec<Dim, double>& x) {
      const waves::Vec3d xl = local(x);
      x_new.push_back(x.template cast<Real>());
      u_new.push_back(in.field ? far_field_vector<Dim, Real>(in.field->velocity(xl, t)) : VecT::Zero());
      a_new.push_back(in.field ? far_field_vector<Dim, Real>(in.field->acceleration(xl, t)) : VecT::Zero());
      const double dyn = in.field ? in.field->dynamic_pressure(xl, t) : 0.0;  // p / rho + g z
      p_new.push_back(Real(std::max(0.0, rho * (dyn - g * xl[2]))));
      ++in.created;
    };
    std::vector<std::uint8_t> inflow(in.lanes.size(), 0);  // submerged lanes the far field flows in through
    // The inflow the submerged lanes' candidates hold that is not yet a point, (Delta/2 - s)/Delta
    // each: the point a candidate becomes on the plane stands for the fluid from Delta/2 behind it
    // to Delta/2 inside, so one Delta/2 behind holds none (the lanes start there, in phase with
    // the fluid). With (Delta - s)/Delta the ledger started half a point per lane ahead and let
    // the inlet fall that far short before making points up.
    double pending = 0;
    for (std::size_t l = 0; l < in.lanes.size(); ++l) {
      double& s = in.behind[l];
      auto at = [&](double behind) { return Vec<Dim, double>(in.lanes[l] - behind * in.normal); };
      const double un = in.field ? far_field_vector<Dim, double>(in.field->velocity(local(at(s)), tm)).dot(in.normal) : 0.0;
      s -= un * double(dt);
      // the ledger's flux: the far field's normal velocity on the lane's site, where it is under water
      const bool submerged = in.field && below_surface(in.lanes[l], tm);
      if (submerged) {
        const double un_site = far_field_vector<Dim, double>(in.field->velocity(local(in.lanes[l]), tm)).dot(in.normal);
        in.flux += un_site * double(dt) / d;
        inflow[l] = un_site > 0;
      }
      for (int guard = 0; s <= 0 && guard < 8; ++guard) {
        const Vec<Dim, double> x = at(s);
        if (below_surface(x, t) && room(x, 0.5 * d)) make(x);
        s += d;
      }
      s = std::min(s, d);  // in outflow the candidate stays at most Delta behind
      if (submerged) pending += (0.5 * d - std::clamp(s, 0.0, d)) / d;
    }
    // the ledger, both ways. Ahead of the far field's inflow by a whole point (the fluid next to
    // the plane holds more than came in, e.g. the corrections pushed it off the plane instead of
    // across), the lanes' new points are withheld, spread over them in turn; short of it, points
    // are made where a submerged inflow lane has room.
    const std::size_t made = x_new.size() - own;
    const double excess = double(in.created - in.removed) - (in.flux - pending);
    const std::size_t withhold = excess >= 1.0 ? std::min(made, static_cast<std::size_t>(excess)) : 0;
    if (withhold > 0) {
      std::vector<std::uint8_t> drop(made, 0);
      for (std::size_t k = 0; k < withhold; ++k) drop[(in.next_lane + k * made / withhold) % made] = 1;
      in.next_lane += 1;
      std::size_t w = own;
      for (std::size_t k = own; k < x_new.size(); ++k) {
        if (drop[k - own]) continue;
        x_new[w] = x_new[k], u_new[w] = u_new[k], a_new[w] = a_new[k], p_new[w] = p_new[k];
        ++w;
      }
      x_new.resize(w), u_new.resize(w), a_new.resize(w), p_new.resize(w);
      in.created -= static_cast<Index>(withhold);
      in.withheld += static_cast<Index>(withhold);
    }
    // points short of the far field's inflow, made where a submerged inflow lane has room
    const std::size_t lanes = in.lanes.size();
    for (std::size_t tried = 0; tried < lanes && in.flux - double(in.created - in.removed) - pending >= 1.0; ++tried) {
      const std::size_t l = in.next_lane++ % lanes;
      const Vec<Dim, double> x = in.lanes[l] + 0.25 * d * in.normal;
      if (inflow[l] && below_surface(x, t) && room(x, 0.5 * d)) make(x);
    }
  }
  return append_fluid_points(x_new, u_new, a_new, p_new, 0);
}

/// The new points go after the fluid points, before this step's boundary points (kept for
/// output), at rest density; returns how many.
template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::append_fluid_points(const std::vector<VecT>& x_new, const std::vector<VecT>& u_new,
                                                     const std::vector<VecT>& a_new, const std::vector<Real>& p_new,
                                                     std::uint8_t surface) {
  const Index added = static_cast<Index>(x_new.size());
  if (added == 0) return 0;
  const auto at = static_cast<std::ptrdiff_t>(n_fluid_);
  auto insert = [&](auto& v, const auto& values) { v.insert(v.begin() + at, values.begin(), values.end()); };
  insert(cloud_.position, x_new);
  insert(cloud_.velocity, u_new);
  insert(cloud_.acceleration, a_new);
  insert(cloud_.acceleration_previous, a_new);
  insert(cloud_.pressure, p_new);
  insert(cloud_.kind, std::vector<PointKind>(x_new.size(), PointKind::fluid));
  insert(cloud_.patch, std::vector<Index>(x_new.size(), -1));
  insert(cloud_.normal, std::vector<VecT>(x_new.size(), VecT::Zero()));
  insert(cloud_.parent, std::vector<Index>(x_new.size(), -1));
  insert(velocity_previous_, u_new);
  density_.insert(density_.begin() + at, x_new.size(), rest_density_);
  free_surface_.insert(free_surface_.begin() + at, x_new.size(), surface);
  free_surface_normal_.insert(free_surface_normal_.begin() + at, x_new.size(), VecT::Zero());
  n_fluid_ += added;
  return added;
}

/// The far field's fluid behind each inlet, as the PBD density (§3.8.3) sees it: the lanes'
/// candidates and the rows a spacing behind them, out to h_P + Delta / 2 behind the plane, where
/// they lie below the far field's surface at t + dt and not above the fluid next to the plane.
/// They weigh as fluid and do not move. Left out within 0.75 Delta of a fluid point (one still
/// behind the plane in outflow): the buffer stands for the fluid beyond, it must not push back
/// on the fluid leaving. Without it the points next to the plane read a density deficit, the
/// corrections spread them across it, and what crossed was removed: the inlet wave tank lost
/// 0.6 % of its water over 24 s (docs/decisions/035-the-far-fields-fluid-beyond-an-inlet.md).
template <int Dim, class Real, class B>
std::vector<typename FluidSolver<Dim, Real, B>::VecT> FluidSolver<Dim, Real, B>::inflow_beyond(Real dt) const {
  std::vector<VecT> out;
  const double t = time_ + double(dt);
  const double d = double(delta_), reach = settings_.pbd_radius * d + 0.5 * d;
  for (const auto& in : inlets_) {
    if (!in.field) continue;
    // the fluid next to the plane (its top bounds the rows; those behind or just inside it keep them clear)
    const Patch<Dim, Real>& pt = patches_[static_cast<std::size_t>(in.patch)];
    std::vector<ClosestPoint<Dim, Real>> c(static_cast<std::size_t>(n_fluid_));
    closest_points(pt, Span<const VecT>{cloud_.position.data(), n_fluid_},
                   Span<ClosestPoint<Dim, Real>>{c.data(), n_fluid_}, Real(2) * delta_);
    std::vector<VecT> near;
    double top = -std::numeric_limits<double>::infinity();
    for (Index i = 0; i < n_fluid_; ++i)
      if (c[static_cast<std::size_t>(i)].found()) {
        near.push_back(cloud_.position[i]);
        top = std::max(top, double(cloud_.position[i][Dim - 1]));
      }
    if (near.empty()) continue;
    std::vector<VecT> rows;
    for (std::size_t l = 0; l < in.lanes.size(); ++l)
      for (double behind = in.behind[l]; behind <= reach; behind += d) {
        const Vec<Dim, double> x = in.lanes[l] - behind * in.normal;
        if (x[Dim - 1] > top + 0.25 * d) continue;
        if (!(x[Dim - 1] - in.field_origin[Dim - 1] < in.field->elevation(waves::at_point<Dim>(x - in.field_origin), t))) continue;
        rows.push_back(x.template cast<Real>());
      }
    const NeighbourLists close = find_neighbours_at<Dim, Real>(Span<const VecT>{near.data(), static_cast<Index>(near.size())},
                                                               Span<const VecT>{rows.data(), static_cast<Index>(rows.size())},
                                                               Real(0.75) * delta_);
    for (Index k = 0; k < static_cast<Index>(rows.size()); ++k)
      if (close.count(k) == 0) out.push_back(rows[static_cast<std::size_t>(k)]);
  }
  return out;
}

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::total_created() const {
  Index n = 0;
  for (const auto& in : inlets_) n += in.created;
  return n;
}

#define GW_INSTANTIATE(D, R)                                                                                   \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::add_inlet(Index, std::shared_ptr<const waves::WaveField>, \
                                                                         const Vec<D, double>&);                 \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::prescribe_inflow(R);                               \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::create_inflow_points(R);                          \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::append_fluid_points(                             \
      const std::vector<Vec<D, R>>&, const std::vector<Vec<D, R>>&, const std::vector<Vec<D, R>>&,           \
      const std::vector<R>&, std::uint8_t);                                                                \
  template std::vector<Vec<D, R>> FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::inflow_beyond(R) const;           \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::total_created() const;
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
