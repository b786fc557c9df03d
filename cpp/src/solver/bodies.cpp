// The bodies phase of the step (thesis §2.8): rigid bodies made of solid patches, moved by a
// prescribed law, the wall conditions their motion gives (2.54, 2.55), and the fluid's load on
// them.
//
// Staggering within a step from t to t + dt:
//   1. boundary points are generated on the walls placed at t (boundary_points.cpp);
//   2. once dt is known, prescribe_wall_motion gives every moving wall point the velocity and
//      acceleration of its body at t + dt: the Dirichlet velocity (no-slip) and the dg/dt of the
//      Neumann pressure rows (3.75) hold at the time the new velocity is for;
//   3. after the pressure solve, integrate_body_loads sums the load on each body;
//   4. after advection, move_bodies places the patches and their boundary points at t + dt;
//      the volume conservation (PBD) then sees the walls where the advected points are, and the
//      wall constraint keeps them in front of the moved walls (boundary_points.cpp).
// Moving geometry costs a transform per query: the BVH stays in the patch's t = 0 coordinates.
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "greenwater/kernels/bodies.hpp"
#include "greenwater/parallel.hpp"
#include "greenwater/solver/fluid_solver.hpp"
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

}  // namespace

template <int Dim, class Real, class B>
Index FluidSolver<Dim, Real, B>::add_body(std::string name, std::vector<Index> patches, MotionLaw<Dim> law) {
  const std::size_t np = patches_.size();
  if (body_of_patch_.empty()) {
    body_of_patch_.assign(np, -1);
    wall_motion_.assign(np, BodyMotion<Dim, Real>{});
    previous_pose_.assign(np, RigidTransform<Dim, Real>{});
    placement_.assign(np, RigidTransform<Dim, Real>{});
    for (std::size_t p = 0; p < np; ++p) previous_pose_[p] = placement_[p] = patches_[p].transform();
  }
  if (!law) throw std::invalid_argument("body '" + name + "': no motion law");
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
  for (Index p : patches) body_of_patch_[static_cast<std::size_t>(p)] = b;
  bodies_.push_back(Body{std::move(name), std::move(patches), std::move(law), {}, {}, {}});
  place_bodies(time_);
  return b;
}

template <int Dim, class Real, class B>
void FluidSolver<Dim, Real, B>::set_body_law(Index body, MotionLaw<Dim> law) {
  if (body < 0 || body >= body_count()) throw std::invalid_argument("set_body_law: no body " + std::to_string(body));
  if (!law) throw std::invalid_argument("set_body_law: no motion law");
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
    bd.now = bd.next = bd.law(t);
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
    bd.next = bd.law(time_ + double(dt));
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
    const Vec<Dim, double> nrm = cloud_.normal[k].template cast<double>();
    const Vec<Dim, double> fp = double(cloud_.pressure[k]) * area * nrm;
    Vec<Dim, double> f = fp;
    if (cloud_.kind[k] == PointKind::wall && mu > 0) {
      const Index i = cloud_.parent[k];
      const Vec<Dim, double> rel = (cloud_.velocity[i] - cloud_.velocity[k]).template cast<double>();
      const Vec<Dim, double> tang = rel - rel.dot(nrm) * nrm;
      const double dist = (cloud_.position[i] - cloud_.position[k]).template cast<double>().norm();
      if (dist > 0) f += mu * area / dist * tang;
    }
    const Vec<Dim, double> r = cloud_.position[k].template cast<double>() - bd.now.centre;
    bd.loads.force += f;
    bd.loads.pressure_force += fp;
    if constexpr (Dim == 2) {
      bd.loads.moment += r[0] * f[1] - r[1] * f[0];
    } else {
      bd.loads.moment += r.cross(f);
    }
    bd.loads.wetted_area += area;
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
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::set_body_law(Index, MotionLaw<D>);           \
  template BodyState<D> FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::body_state(Index) const;             \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::place_bodies(double);                        \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::prescribe_wall_motion(R);                    \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::integrate_body_loads();                      \
  template void FluidSolver<D, R, GW_INSTANTIATION_BACKEND>::move_bodies();
#include "greenwater/instantiations.inc"
#undef GW_INSTANTIATE

}  // namespace gw
