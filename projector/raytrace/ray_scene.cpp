#include "projector/raytrace/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace projector {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(const meshprep::Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  const meshprep::Box3 bounds = mesh.bounds();
  origin_ = bounds.empty() ? glm::dvec3(0.0) : bounds.center();
  extent_ = bounds.diagonal();
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  // Robust mode: watertight traversal, no cracks along shared edges.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertex_count()));
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const glm::vec3 p(mesh.positions[i] - origin_);
    v[3 * i] = p.x;
    v[3 * i + 1] = p.y;
    v[3 * i + 2] = p.z;
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.face_count()));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    idx[3 * f] = mesh.faces[f].x;
    idx[3 * f + 1] = mesh.faces[f].y;
    idx[3 * f + 2] = mesh.faces[f].z;
  }
  // Normals from the double-precision mesh: Embree's Ng has the opposite
  // orientation and float rounding.
  normals_.resize(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const glm::uvec3 t = mesh.faces[f];
    const glm::dvec3 n =
        glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
    const double len = glm::length(n);
    normals_[f] = len > 0 ? glm::vec3(n / len) : glm::vec3(0.0f);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: scene build failed (error " + std::to_string(rtcGetDeviceError(impl_->device)) +
                             ")");
}

RayScene::~RayScene() = default;

Hit RayScene::intersect(const glm::dvec3& origin, const glm::dvec3& dir, float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  const glm::vec3 o(origin - origin_);
  rh.ray.org_x = o.x;
  rh.ray.org_y = o.y;
  rh.ray.org_z = o.z;
  rh.ray.dir_x = static_cast<float>(dir.x);
  rh.ray.dir_y = static_cast<float>(dir.y);
  rh.ray.dir_z = static_cast<float>(dir.z);
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xffffffffu;
  rh.ray.time = 0.0f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = rh.ray.tfar;
  h.face = rh.hit.primID;
  h.u = rh.hit.u;
  h.v = rh.hit.v;
  h.normal = normals_[h.face];
  return h;
}

void RayScene::trace(const glm::dvec3* origins, bool many_origins, const glm::dvec3* dirs, std::size_t n, Hit* out,
                     float tnear, float tfar) const {
  if (n == 0) return;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  glm::vec3 o(origins[0] - origin_);
  for (std::size_t at = 0; at < n; at += 16) {
    const std::size_t m = std::min<std::size_t>(16, n - at);
    for (std::size_t i = 0; i < 16; ++i) {
      const bool on = i < m;
      valid[i] = on ? -1 : 0;
      const glm::dvec3 d = on ? dirs[at + i] : glm::dvec3(0, 0, 1);
      if (many_origins && on) o = glm::vec3(origins[at + i] - origin_);
      rh.ray.org_x[i] = o.x, rh.ray.org_y[i] = o.y, rh.ray.org_z[i] = o.z;
      rh.ray.dir_x[i] = static_cast<float>(d.x), rh.ray.dir_y[i] = static_cast<float>(d.y),
      rh.ray.dir_z[i] = static_cast<float>(d.z);
      rh.ray.tnear[i] = tnear, rh.ray.tfar[i] = tfar;
      rh.ray.mask[i] = 0xffffffffu, rh.ray.time[i] = 0.0f, rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &rh);
    for (std::size_t i = 0; i < m; ++i) {
      Hit& h = out[at + i];
      h = Hit{};
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      h.t = rh.ray.tfar[i];
      h.face = rh.hit.primID[i];
      h.u = rh.hit.u[i];
      h.v = rh.hit.v[i];
      h.normal = normals_[h.face];
    }
  }
}

bool RayScene::occluded(const glm::dvec3& origin, const glm::dvec3& dir, float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  const glm::vec3 o(origin - origin_);
  r.org_x = o.x;
  r.org_y = o.y;
  r.org_z = o.z;
  r.dir_x = static_cast<float>(dir.x);
  r.dir_y = static_cast<float>(dir.y);
  r.dir_z = static_cast<float>(dir.z);
  r.tnear = tnear;
  r.tfar = tfar;
  r.mask = 0xffffffffu;
  r.time = 0.0f;
  r.flags = 0;
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace projector
