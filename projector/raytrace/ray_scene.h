// An Embree scene of a mesh, built once and traced many times (thread-safe
// queries). Embree is single precision: the mesh is rebased to a local origin
// in double first, so georeferenced scenes (1e5..1e6 m) keep their detail.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "meshprep/mesh.h"

namespace projector {

struct Hit {
  float t = std::numeric_limits<float>::infinity();  ///< distance along the unit direction
  std::uint32_t face = 0xffffffffu;                  ///< face index in the mesh
  float u = 0, v = 0;                                ///< barycentrics of vertices 1 and 2
  glm::vec3 normal{0.0f};                            ///< unit geometric normal (winding order)
  bool hit() const { return face != 0xffffffffu; }
};

class RayScene {
 public:
  /// Builds the BVH of `mesh`. The geometry is copied (into Embree's buffers,
  /// and unit face normals computed in double): `mesh` need not outlive it.
  explicit RayScene(const meshprep::Mesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// First hit along `dir` (unit) from `origin` (world, double) within
  /// [tnear, tfar].
  Hit intersect(const glm::dvec3& origin, const glm::dvec3& dir, float tnear = 0.0f,
                float tfar = std::numeric_limits<float>::infinity()) const;
  /// First hits of `n` rays from one origin along `dirs` (unit), into `out`,
  /// in packets of 16 (Embree's rtcIntersect16): coherent rays, as an
  /// image's neighbouring pixels, trace faster together. The hits are intersect()'s, but for which of
  /// two faces at the same distance (a shared edge) a ray takes.
  void intersect(const glm::dvec3& origin, const glm::dvec3* dirs, std::size_t n, Hit* out, float tnear = 0.0f,
                 float tfar = std::numeric_limits<float>::infinity()) const {
    trace(&origin, false, dirs, n, out, tnear, tfar);
  }
  /// An image row's rays from `origin`: dir(x) for x in [0, width), traced
  /// in packets (as above); then use(x, hit) for each.
  template <class Dir, class Use>
  void intersect_row(const glm::dvec3& origin, int width, Dir dir, Use use) const {
    std::vector<glm::dvec3> dirs(static_cast<std::size_t>(std::max(width, 0)));
    std::vector<Hit> hits(dirs.size());
    for (int x = 0; x < width; ++x) dirs[std::size_t(x)] = dir(x);
    intersect(origin, dirs.data(), dirs.size(), hits.data());
    for (int x = 0; x < width; ++x) use(x, hits[std::size_t(x)]);
  }
  /// The same, each ray from its own origin.
  void intersect(const glm::dvec3* origins, const glm::dvec3* dirs, std::size_t n, Hit* out, float tnear = 0.0f,
                 float tfar = std::numeric_limits<float>::infinity()) const {
    trace(origins, true, dirs, n, out, tnear, tfar);
  }
  /// Whether anything lies along `dir` within (tnear, tfar).
  bool occluded(const glm::dvec3& origin, const glm::dvec3& dir, float tnear, float tfar) const;

  const glm::dvec3& origin() const { return origin_; }
  /// The diagonal of the mesh's bounds (0 when empty): the scale offsets
  /// and distances that follow the scene are fractions of.
  double extent() const { return extent_; }
  std::size_t face_count() const { return normals_.size(); }

 private:
  void trace(const glm::dvec3* origins, bool many_origins, const glm::dvec3* dirs, std::size_t n, Hit* out, float tnear,
             float tfar) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  glm::dvec3 origin_;
  double extent_ = 0;
  std::vector<glm::vec3> normals_;  ///< unit, right-handed (counter-clockwise = front)
};

}  // namespace projector
