// The optional Embree point-query path of closest_points (GREENWATER_WITH_EMBREE); private to
// the library. Embree culls with its own BVH over the triangles (single precision, CPU); the
// distances, the pseudo-normals and the tie rule are this library's (kernels/patch_queries.hpp),
// so both paths return the same points.
#pragma once

#include <memory>
#include <mutex>

#include "greenwater/geometry.hpp"

namespace gw::detail {

struct EmbreeScene;  // embree_scene.cpp

/// A patch's Embree scene, built on first use; copies of a patch share it.
struct EmbreeCache {
  std::once_flag once;
  std::shared_ptr<const EmbreeScene> scene;
};

#ifdef GREENWATER_HAVE_EMBREE
template <class Real>
std::shared_ptr<const EmbreeScene> make_embree_scene(const Patch<3, Real>& patch);

template <class Real>
void embree_closest_points(const EmbreeScene& scene, const PatchView<3, Real>& patch, Span<const Vec<3, Real>> x,
                           Span<ClosestPoint<3, Real>> out, Real max_distance);
#endif

}  // namespace gw::detail
