// Closest points through Embree's point queries (optional, GREENWATER_WITH_EMBREE); see
// embree_scene.hpp. Compiled only when Embree 3 or 4 is found.
#include "embree_scene.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#if GREENWATER_EMBREE_VERSION >= 4
#include <embree4/rtcore.h>
#else
#include <embree3/rtcore.h>
#endif

#include "greenwater/parallel.hpp"

namespace gw::detail {

namespace {

/// One Embree device for every scene of the process, released with the last scene.
struct Device {
  RTCDevice handle = nullptr;
  Device() : handle(rtcNewDevice(nullptr)) {
    if (!handle) throw std::runtime_error("Embree: rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  }
  ~Device() { rtcReleaseDevice(handle); }
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
};

std::shared_ptr<Device> shared_device() {
  static std::mutex mutex;
  static std::weak_ptr<Device> cached;
  const std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<Device> d = cached.lock();
  if (!d) {
    d = std::make_shared<Device>();
    cached = d;
  }
  return d;
}

}  // namespace

struct EmbreeScene {
  std::shared_ptr<Device> device;
  RTCScene scene = nullptr;
  float scale = 0;  // largest |coordinate| of the vertices, for the single-precision margin
  ~EmbreeScene() {
    if (scene) rtcReleaseScene(scene);
  }
};

template <class Real>
std::shared_ptr<const EmbreeScene> make_embree_scene(const Patch<3, Real>& patch) {
  auto s = std::make_shared<EmbreeScene>();
  s->device = shared_device();
  const RTCDevice dev = s->device->handle;
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  const auto& v = patch.vertices();
  const auto& t = patch.primitives();
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), v.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), t.size()));
  if (!vb || !ib) {
    rtcReleaseGeometry(g);
    throw std::runtime_error("Embree: cannot allocate the buffers of patch '" + patch.name() + "'");
  }
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      vb[3 * i + k] = static_cast<float>(v[i][k]);
      s->scale = std::max(s->scale, std::abs(vb[3 * i + k]));
    }
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(t[i][k]);
  rtcCommitGeometry(g);
  s->scene = rtcNewScene(dev);
  rtcAttachGeometry(s->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(s->scene);
  const RTCError err = rtcGetDeviceError(dev);
  if (err != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: building the scene of patch '" + patch.name() + "' failed (error " +
                             std::to_string(err) + ")");
  return s;
}

namespace {

template <class Real>
struct QueryState {
  const PatchView<3, Real>* patch;
  Vec<3, Real> xb;  // body coordinates, full precision
  Real best_d2;
  Index best_p;
  PrimitivePoint<3, Real> best_c;
  float margin;  // single-precision round-off of the vertices and of the query location
};

template <class Real>
bool point_query(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState<Real>*>(args->userPtr);
  const Index p = static_cast<Index>(args->primID);
  const PrimitivePoint<3, Real> c = closest_on_primitive(*s->patch, p, s->xb);
  if (!closer(c.distance2, p, s->best_d2, s->best_p)) return false;
  s->best_d2 = c.distance2, s->best_p = p, s->best_c = c;
  // Shrink the search sphere, conservatively: Embree's boxes hold the float-rounded triangles.
  const float r = std::nextafter(static_cast<float>(std::sqrt(double(c.distance2))),
                                 std::numeric_limits<float>::infinity()) + s->margin;
  if (r < args->query->radius) {
    args->query->radius = r;
    return true;
  }
  return false;
}

}  // namespace

template <class Real>
void embree_closest_points(const EmbreeScene& scene, const PatchView<3, Real>& patch, Span<const Vec<3, Real>> x,
                           Span<ClosestPoint<3, Real>> out, Real max_distance) {
  const float eps = 4 * std::numeric_limits<float>::epsilon();
  parallel_for_dynamic(backend::OpenMP{}, x.size, [&](Index i) {
    QueryState<Real> s;
    s.patch = &patch;
    s.xb = patch.transform.to_body(x[i]);
    s.best_d2 = max_distance * max_distance;
    s.best_p = -1;
    s.margin = eps * (scene.scale + static_cast<float>(s.xb.template lpNorm<Eigen::Infinity>()));
    RTCPointQuery q;
    q.x = static_cast<float>(s.xb[0]);
    q.y = static_cast<float>(s.xb[1]);
    q.z = static_cast<float>(s.xb[2]);
    q.time = 0.f;
    q.radius = std::isfinite(double(max_distance))
                   ? std::nextafter(static_cast<float>(max_distance), std::numeric_limits<float>::infinity()) + s.margin
                   : std::numeric_limits<float>::infinity();
    if (!(max_distance >= Real(0))) {
      out[i] = ClosestPoint<3, Real>{};
      return;
    }
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene.scene, &q, &context, &point_query<Real>, &s);
    out[i] = s.best_p < 0 ? ClosestPoint<3, Real>{} : finish_closest_point(patch, s.xb, s.best_p, s.best_c);
  });
}

template std::shared_ptr<const EmbreeScene> make_embree_scene<float>(const Patch<3, float>&);
template std::shared_ptr<const EmbreeScene> make_embree_scene<double>(const Patch<3, double>&);
template void embree_closest_points<float>(const EmbreeScene&, const PatchView<3, float>&, Span<const Vec<3, float>>,
                                           Span<ClosestPoint<3, float>>, float);
template void embree_closest_points<double>(const EmbreeScene&, const PatchView<3, double>&,
                                            Span<const Vec<3, double>>, Span<ClosestPoint<3, double>>, double);

}  // namespace gw::detail
