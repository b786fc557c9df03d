// The bodies phase of the step (thesis §2.8): rigid bodies made of solid patches, moved by a
// prescribed law, the wall conditions their motion gives (2.54, 2.55), and the fluid's load on
// them.
//
// Staggering within a step from t to t + dt:
//   1. boundary points are generated on the walls placed at t (boundary_points.cpp);
//   2. once dt is known, prescribe_wall_motion gives every moving wall point the velocity and
//      acceleration of its body at t + dt: the Dirichlet velocity (no-slip) and the dg/dt of the
//      Neumann pressure rows (3.75) hold at the time the new velocity is for;
//   3. after the pressure solve, integrate_body_loads sums the load on each body, and
//      correct_free_bodies moves each free body again, from t, with that load: the load of the
//      walls at t (what symplectic Euler needs), where step 2 had the step before's;
//   4. after advection, move_bodies places the patches and their boundary points at t + dt;
//      the volume conservation (PBD) then sees the walls where the advected points are, and the
//      wall constraint keeps them in front of the moved walls (boundary_points.cpp).
// Moving geometry costs a transform per query: the BVH stays in the patch's t = 0 coordinates.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "greenwater/kernels/bodies.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/solver/free_body.hpp"
#include "../instantiation_backend.hpp"

namespace gw {

namespace {

/// The patch's transform when its body is at `pose`: the body's motion after the patch's own
/// placement in the case (its rotate / translate), x = pose(placement(x0)).
template <int Dim, class Real>
RigidTransform<Dim, Real> placed(const RigidTransform<Dim, Real>& pose, const RigidTransform<Dim, Real>& placement) {
  RigidTransform<Dim, Real> t;
  t.rotation = pose.rotation * placement.rotation;
  t.translation = pose.rotation * placement.translation + pose.translation;
  return t;
}

/// The moment r x f about the centre: out of plane in 2D, a vector in 3D.
template <int Dim>
Curl<Dim, double> moment_of(const Vec<Dim, double>& r, const Vec<Dim, double>& f) {
  if constexpr (Dim == 2) {
    return r[0] * f[1] - r[1] * f[0];
  } else {
    return r.cross(f);
  }
}

/// The viscous shear stress on a no-slip wall at boundary point k: rho nu (u_t - g_t) / d, from
/// its parent fluid point at distance d (zero on a free-slip wall or without viscosity).
template <int Dim, class Real>
Vec<Dim, double> wall_shear(const PointCloud<Dim, Real>& c, Index k, double mu) {
  if (c.kind[k] != PointKind::wall || !(mu > 0)) return Vec<Dim, double>::Zero();
  const Vec<Dim, double> nrm = c.normal[k].template cast<double>();
  const Index i = c.parent[k];
  const Vec<Dim, double> rel = (c.velocity[i] - c.velocity[k]).template cast<double>();
  const double dist = (c.position[i] - c.position[k]).template cast<double>().norm();
  if (!(dist > 0)) return Vec<Dim, double>::Zero();
  return mu / dist * (rel - rel.dot(nrm) * nrm);
}

}  // namespace

/// The checks of add_body and add_free_body: the patches exist and are in no body yet.
template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::claim_patches(const std::string& name, const std::vector<Index>& patches) {
  const std::size_t np = patches_.size();
  if (body_of_patch_.empty()) {
    body_of_patch_.assign(np, -1);
    wall_motion_.assign(np, BodyMotion<Dim, Real>{});
    previous_pose_.assign(np, RigidTransform<Dim, Real>{});
    placement_.assign(np, RigidTransform<Dim, Real>{});
    for (std::size_t p = 0; p < np; ++p) previous_pose_[p] = placement_[p] = patches_[p].transform();
  }
  if (patches.empty()) throw std::invalid_argument("body '" + name + "': no patches");
  const Index b = static_cast<Index>(bodies_.size());
  for (Index p : patches) {
    if (p < 0 || static_cast<std::size_t>(p) >= np)
      throw std::invalid_argument("body '" + name + "': patch index " + std::to_string(p) + " is not a solid patch (0.." +
                                  std::to_string(np) + ")");
    if (body_of_patch_[static_cast<std::size_t>(p)] >= 0)
      throw std::invalid_argument("body '" + name + "': patch '" + patches_[static_cast<std::size_t>(p)].name() +
                                  "' already moves with body '" +
                                  bodies_[static_cast<std::size_t>(body_of_patch_[static_cast<std::size_t>(p)])].name + "'");
  }
  return b;
}

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::add_body(std::string name, std::vector<Index> patches, MotionLaw<Dim> law) {
  if (!law) throw std::invalid_argument("body '" + name + "': no motion law");
  const Index b = claim_patches(name, patches);
  for (Index p : patches) body_of_patch_[static_cast<std::size_t>(p)] = b;
  bodies_.push_back(Body{std::move(name), std::move(patches), std::move(law), {}, {}, {}, nullptr});
  place_bodies(time_);
  return b;
}

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::add_free_body(std::string name, std::vector<Index> patches,
                                               const FreeBodyProperties<Dim>& properties, const Vec<Dim, double>& velocity,
                                               const Curl<Dim, double>& angular_velocity) {
  bool positive_inertia = true;
  if constexpr (Dim == 2) {
    positive_inertia = properties.inertia > 0;
  } else {
    positive_inertia = properties.inertia.llt().info() == Eigen::Success;
  }
  if (!(properties.mass > 0) || !positive_inertia)
    throw std::invalid_argument("body '" + name + "': a free body needs a positive mass and a positive definite inertia");
  const Index b = claim_patches(name, patches);
  for (Index p : patches) body_of_patch_[static_cast<std::size_t>(p)] = b;
  Body bd{std::move(name), std::move(patches), MotionLaw<Dim>{}, {}, {}, {},
          std::make_shared<const FreeBodyProperties<Dim>>(properties)};
  bd.now.centre = properties.centre0;
  bd.now.pose.translation = Vec<Dim, double>::Zero();
  bd.now.velocity = velocity;
  bd.now.angular_velocity = angular_velocity;
  // a constrained degree of freedom keeps its initial velocity (free_body.hpp)
  bd.next = bd.now;
  bodies_.push_back(std::move(bd));
  place_bodies(time_);
  return b;
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::set_body_law(Index body, MotionLaw<Dim> law) {
  if (body < 0 || body >= body_count()) throw std::invalid_argument("set_body_law: no body " + std::to_string(body));
  if (!law) throw std::invalid_argument("set_body_law: no motion law");
  if (bodies_[static_cast<std::size_t>(body)].free)
    throw std::invalid_argument("set_body_law: body '" + bodies_[static_cast<std::size_t>(body)].name +
                                "' is free (moved by its loads); only prescribed bodies take a law");
  bodies_[static_cast<std::size_t>(body)].law = std::move(law);
}

template <int Dim, class Real, class B>
BodyState<Dim> FluidSolver<Dim, Real, B>::body_state(Index body) const {
  if (body < 0 || body >= body_count()) throw std::invalid_argument("body_state: no body " + std::to_string(body));
  const Body& bd = bodies_[static_cast<std::size_t>(body)];
  return BodyState<Dim>{bd.name, bd.patches, bd.now, bd.loads};
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::place_bodies(double t) {
  for (auto& bd : bodies_) {
    if (bd.law) bd.now = bd.law(t);  // a free body is where its state says
    bd.next = bd.now;
    const BodyMotion<Dim, Real> m = bd.now.template cast<Real>();
    for (Index p : bd.patches) {
      const auto q = static_cast<std::size_t>(p);
      patches_[q].set_transform(placed(m.pose, placement_[q]));
      previous_pose_[q] = patches_[q].transform();
      wall_motion_[q] = m;
    }
  }
}

/// Step 2 above: the motion at t + dt, and the moving wall points' g (2.54) and dg/dt (2.55)
/// for it. A wall point generated on the wall at t is the body point that is at
/// pose(t + dt) pose(t)^-1 x_b at t + dt: its velocity and acceleration are taken there.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::prescribe_wall_motion(Real dt) {
  if (bodies_.empty()) return;
  for (auto& bd : bodies_) {
    if (bd.free) {
      // (2.52), (2.53) with the last step's load; the added mass m* stabilises the staggering
      const FreeBodyProperties<Dim>& fp = *bd.free;
      const double ms = fp.added_mass >= 0 ? fp.added_mass
                                           : automatic_added_mass<Dim>(settings_.density, bd.loads.wetted_area);
      Vec<Dim, double> g;
      for (int a = 0; a < Dim; ++a) g[a] = settings_.gravity[a];
      const BodyLoads<Dim>& l = bd.loads;
      if (steps_ == 0) {
        // no load is known before the first pressure solve: the body keeps its initial motion
        // for one step (a_1 = a_0 = 0), rather than falling freely through water that holds it
        bd.next = advance_free_body<Dim>(fp, bd.now, -fp.mass * g, detail::zero_curl(static_cast<Curl<Dim, double>*>(nullptr)), g, 0.0,
                                         double(dt));
      } else {
        bd.next = advance_free_body<Dim>(fp, bd.now, fp.surface_loads ? l.surface_force : l.force,
                                         fp.surface_loads ? l.surface_moment : l.moment, g, ms, double(dt));
      }
      contact_fixed_walls(bd);
    } else {
      bd.next = bd.law(time_ + double(dt));
    }
    const BodyMotion<Dim, Real> m = bd.next.template cast<Real>();
    for (Index p : bd.patches) wall_motion_[static_cast<std::size_t>(p)] = m;
  }
  // the wall points lie on the patches as they are now, at t (their transform since move_bodies)
  const std::size_t np = patches_.size();
  std::vector<RigidTransform<Dim, Real>> start(np), next(np);
  std::vector<VecT> surface(np);
  for (std::size_t q = 0; q < np; ++q) {
    start[q] = patches_[q].transform();
    next[q] = body_of_patch_[q] >= 0 ? placed(wall_motion_[q].pose, placement_[q]) : start[q];
    surface[q] = walls_[q].surface_velocity;
  }
  const Index nf = n_fluid_;
  parallel_for(B{}, cloud_.size() - nf,
               WallMotionKernel<Dim, Real>{nf, cloud_.patch.data(), cloud_.parent.data(), cloud_.kind.data(),
                                           cloud_.position.data(), cloud_.normal.data(), body_of_patch_.data(),
                                           wall_motion_.data(), next.data(), start.data(), surface.data(),
                                           cloud_.velocity.data(), cloud_.acceleration.data()});
}

/// A free body's vertices against the fixed solid patches, at its placement for t + dt: a vertex
/// closer to a wall than Delta/2 (the fluid's clearance) is pushed out and loses its velocity
/// into the wall (free_body.hpp, resolve_contact). A few passes settle several contacts.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::contact_fixed_walls(Body& bd) {
  const double margin = 0.5 * double(delta_);
  for (int pass = 0; pass < 4; ++pass) {
    bool touched = false;
    for (Index p : bd.patches) {
      const auto q = static_cast<std::size_t>(p);
      const RigidTransform<Dim, Real> to_world = placed(bd.next.template cast<Real>().pose, placement_[q]);
      for (const VecT& v : patches_[q].vertices()) {
        const VecT x = to_world.to_world(v);
        for (std::size_t f = 0; f < patches_.size(); ++f) {
          if (body_of_patch_[f] >= 0) continue;
          const auto c = closest_point(patches_[f], x, Real(2 * margin));
          if (!c.found()) continue;
          const double depth = double(c.signed_distance) + margin;  // the normal points out of the fluid
          if (depth <= 0) continue;
          resolve_contact<Dim>(*bd.free, bd.next, x.template cast<double>(), c.normal.template cast<double>(), depth);
          touched = true;
        }
      }
    }
    if (!touched) break;
  }
}

/// Step 3 above: the fluid's force on each body and its moment about the centre of gravity,
/// from its boundary points, each standing for Delta^(d-1) of wall (the thesis's sum of p n
/// Delta^(d-1)): the pressure p_b n_b (n_b out of the fluid, so into the body) and, on a no-slip
/// wall, the viscous shear rho nu (u_t - g_t) / d of the parent fluid point at distance d.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::integrate_body_loads() {
  if (bodies_.empty()) return;
  for (auto& bd : bodies_) bd.loads = BodyLoads<Dim>{};
  const double area = std::pow(double(delta_), Dim - 1);
  const double mu = settings_.density * settings_.viscosity;
  const Index nf = n_fluid_, n = cloud_.size();
  for (Index k = nf; k < n; ++k) {
    const Index body = body_of_patch_[static_cast<std::size_t>(cloud_.patch[k])];
    if (body < 0) continue;
    Body& bd = bodies_[static_cast<std::size_t>(body)];
    const Vec<Dim, double> fp = double(cloud_.pressure[k]) * area * cloud_.normal[k].template cast<double>();
    const Vec<Dim, double> f = fp + area * wall_shear(cloud_, k, mu);
    bd.loads.force += f;
    bd.loads.pressure_force += fp;
    bd.loads.moment += moment_of<Dim>(cloud_.position[k].template cast<double>() - bd.now.centre, f);
    bd.loads.wetted_area += area;
  }
  integrate_surface_loads();
}

/// A free body's motion to t + dt again, from this step's load (the walls at t), where
/// prescribe_wall_motion took the step before's (the walls at t - dt). That prediction gave the
/// pressure solve the walls' acceleration a*; the load it returned is F ~ F_r - m_a a* (F_r the
/// part that depends on where the walls are, m_a the fluid's added mass), so the correction
/// (m + m*) a = F + m g + m* a* keeps the added-mass stabilisation of free_body.hpp. A restoring
/// load one step late is anti-damped, by a damping ratio of -omega dt / 2: the floating box's roll
/// (omega = 6.6 rad/s, dt = 8.6 ms) grew from 0.3 to 6 degrees in 10 s
/// (docs/decisions/019-free-body-coupling.md).
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::correct_free_bodies(Real dt) {
  for (auto& bd : bodies_) {
    if (!bd.free) continue;
    const FreeBodyProperties<Dim>& fp = *bd.free;
    const double ms = fp.added_mass >= 0 ? fp.added_mass : automatic_added_mass<Dim>(settings_.density, bd.loads.wetted_area);
    Vec<Dim, double> g;
    for (int a = 0; a < Dim; ++a) g[a] = settings_.gravity[a];
    BodyMotion<Dim, double> from = bd.now;  // the state at t with the acceleration the fluid saw
    from.acceleration = bd.next.acceleration;
    from.angular_acceleration = bd.next.angular_acceleration;
    const BodyLoads<Dim>& l = bd.loads;
    bd.next = advance_free_body<Dim>(fp, from, fp.surface_loads ? l.surface_force : l.force,
                                     fp.surface_loads ? l.surface_moment : l.moment, g, ms, double(dt));
    contact_fixed_walls(bd);
  }
}

/// The load of integrate_body_loads over the real geometry: each segment (triangle) of a body's
/// patches is cut into pieces no longer than Delta/4 (triangles into sub-triangles of edges up to
/// Delta/3); at each piece's centre the traction of the body's boundary points within Delta is
/// interpolated with the weights (1 - r/Delta)^2, and the piece counts as wet when a boundary
/// point lies within 0.75 Delta of it (boundary points stand Delta apart on a wetted wall). The
/// pressure acts along the exact normal of the primitive; the shear is the interpolated one.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::integrate_surface_loads() {
  const double delta = double(delta_);
  const double mu = settings_.density * settings_.viscosity;
  const Index nf = n_fluid_, n = cloud_.size();
  // the traction parts of each body boundary point, and a hash grid of cell Delta over them
  struct Sample {
    Vec<Dim, double> x, shear;
    double p;
  };
  std::vector<std::vector<Sample>> samples(bodies_.size());
  for (Index k = nf; k < n; ++k) {
    const Index body = body_of_patch_[static_cast<std::size_t>(cloud_.patch[k])];
    if (body < 0) continue;
    const Sample smp{cloud_.position[k].template cast<double>(), wall_shear(cloud_, k, mu), double(cloud_.pressure[k])};
    samples[static_cast<std::size_t>(body)].push_back(smp);
  }
  auto cell_of = [delta](const Vec<Dim, double>& x) {
    std::array<long long, Dim> c;
    for (int a = 0; a < Dim; ++a) c[static_cast<std::size_t>(a)] = static_cast<long long>(std::floor(x[a] / delta));
    return c;
  };
  auto key_of = [](const std::array<long long, Dim>& c) {
    long long k = 0;
    for (int a = 0; a < Dim; ++a) k = k * 2654435761LL + c[static_cast<std::size_t>(a)];
    return k;
  };
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    Body& bd = bodies_[b];
    bd.loads.surface_force = Vec<Dim, double>::Zero();
    bd.loads.surface_moment = detail::zero_curl(static_cast<Curl<Dim, double>*>(nullptr));
    bd.loads.surface_wetted_area = 0;
    if (samples[b].empty()) continue;
    std::unordered_map<long long, std::vector<std::size_t>> grid;
    for (std::size_t s = 0; s < samples[b].size(); ++s) grid[key_of(cell_of(samples[b][s].x))].push_back(s);
    auto add = [&](const Vec<Dim, double>& x, const Vec<Dim, double>& nrm, double da) {
      const auto c = cell_of(x);
      double wsum = 0, p = 0, nearest = std::numeric_limits<double>::infinity();
      Vec<Dim, double> shear = Vec<Dim, double>::Zero();
      std::array<long long, Dim> o{};
      const int cells = Dim == 2 ? 9 : 27;
      for (int m = 0; m < cells; ++m) {
        int r = m;
        for (int a = 0; a < Dim; ++a) o[static_cast<std::size_t>(a)] = c[static_cast<std::size_t>(a)] + (r % 3) - 1, r /= 3;
        const auto it = grid.find(key_of(o));
        if (it == grid.end()) continue;
        for (std::size_t s : it->second) {
          const double d = (samples[b][s].x - x).norm();
          nearest = std::min(nearest, d);
          if (d >= delta) continue;
          const double w = (1 - d / delta) * (1 - d / delta);
          wsum += w;
          p += w * samples[b][s].p;
          shear += w * samples[b][s].shear;
        }
      }
      if (!(nearest < 0.75 * delta) || !(wsum > 0)) return;
      const Vec<Dim, double> f = da * (p / wsum * nrm + shear / wsum);
      bd.loads.surface_force += f;
      bd.loads.surface_moment += moment_of<Dim>(x - bd.now.centre, f);
      bd.loads.surface_wetted_area += da;
    };
    for (Index q : bd.patches) {
      const Patch<Dim, Real>& patch = patches_[static_cast<std::size_t>(q)];
      const RigidTransform<Dim, Real>& to_world = patch.transform();
      for (Index e = 0; e < patch.size(); ++e) {
        const Simplex<Dim> sx = patch.primitives()[static_cast<std::size_t>(e)];
        const Vec<Dim, double> nrm = to_world.direction_to_world(patch.face_normals()[static_cast<std::size_t>(e)])
                                         .template cast<double>();
        std::array<Vec<Dim, double>, Dim> v;
        for (int k = 0; k < Dim; ++k)
          v[static_cast<std::size_t>(k)] = to_world.to_world(patch.vertices()[static_cast<std::size_t>(sx[k])]).template cast<double>();
        if constexpr (Dim == 2) {
          const double len = (v[1] - v[0]).norm();
          const int pieces = std::max(1, static_cast<int>(std::ceil(4 * len / delta)));
          for (int k = 0; k < pieces; ++k)
            add(v[0] + (k + 0.5) / pieces * (v[1] - v[0]), nrm, len / pieces);
        } else {
          const double edge = std::max({(v[1] - v[0]).norm(), (v[2] - v[1]).norm(), (v[0] - v[2]).norm()});
          const int m = std::max(1, static_cast<int>(std::ceil(3 * edge / delta)));
          const Vec<3, double> e1 = (v[1] - v[0]) / m, e2 = (v[2] - v[0]) / m;
          const double da = 0.5 * e1.cross(e2).norm();
          for (int i = 0; i < m; ++i)
            for (int j = 0; i + j < m; ++j) {
              add(v[0] + (i + 1.0 / 3) * e1 + (j + 1.0 / 3) * e2, nrm, da);  // the upright sub-triangle
              if (i + j + 1 < m) add(v[0] + (i + 2.0 / 3) * e1 + (j + 2.0 / 3) * e2, nrm, da);  // the inverted one
            }
        }
      }
    }
  }
}

/// Step 4 above: each body's patches to their placement at t + dt, and their boundary points
/// with them (position and normal), so that the volume conservation that follows sees the walls
/// where the advected points are: with the wall points left at t, a tank translating with its
/// water pushed the water back by the wall's displacement every step.
template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::move_bodies() {
  for (auto& bd : bodies_) {
    const BodyMotion<Dim, Real> m = bd.next.template cast<Real>();
    for (Index p : bd.patches) {
      const auto q = static_cast<std::size_t>(p);
      previous_pose_[q] = patches_[q].transform();
      patches_[q].set_transform(placed(m.pose, placement_[q]));
    }
    bd.now = bd.next;
  }
  std::vector<RigidTransform<Dim, Real>> now(patches_.size());
  for (std::size_t q = 0; q < patches_.size(); ++q) now[q] = patches_[q].transform();
  const Index nf = n_fluid_;
  parallel_for(B{}, cloud_.size() - nf,
               CarryWithBodyKernel<Dim, Real>{nf, cloud_.patch.data(), body_of_patch_.data(), now.data(),
                                              previous_pose_.data(), cloud_.position.data(), cloud_.normal.data()});
}

#define GW_INSTANTIATE(D, R)                                                                              \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::add_body(std::string, std::vector<Index>,   \
                                                                       MotionLaw<D>);                     \
  template Index FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::add_free_body(                              \
      std::string, std::vector<Index>, const FreeBodyProperties<D>&, const Vec<D, double>&,               \
      const Curl<D, double>&);                                                                            \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::set_body_law(Index, MotionLaw<D>);           \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::correct_free_bodies(R);                      \
  template BodyState<D> FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::body_state(Index) const;             \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::place_bodies(double);                        \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::prescribe_wall_motion(R);                    \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::integrate_body_loads();                      \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::move_bodies();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
