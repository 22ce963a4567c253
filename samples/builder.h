// Internal to the sample generator: adds parametric parts to a mesh. Each
// part gets its own vertices (parts meet with unwelded seams, as real
// exports do) and a source index per quad.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "meshprep/algo/random.h"
#include "meshprep/mesh.h"

namespace samples {

/// The sample's generator (splitmix64): the same seed gives the same scene
/// on every machine and standard library.
using Rng = meshprep::SplitMix64;

/// Smooth band-limited noise in about [-1, 1]: a sum of random plane waves.
class WaveNoise {
 public:
  WaveNoise(std::uint64_t seed, int waves, double min_freq, double max_freq);
  double operator()(const glm::dvec3& p) const;

 private:
  struct Wave {
    glm::dvec3 k;
    double phase, amp;
  };
  std::vector<Wave> waves_;
};

class Builder {
 public:
  using SurfaceFn = std::function<glm::dvec3(double u, double v)>;
  using ColorFn = std::function<glm::vec4(const glm::dvec3& p)>;

  std::uint32_t material(const std::string& name, const glm::vec4& base_color, float metallic = 0.0f,
                         float roughness = 1.0f);

  /// A grid of nu x nv quads over P(u, v), u, v in [0, 1]. The front side is
  /// dP/du x dP/dv. UVs are (u * uv_scale.x, v * uv_scale.y).
  void surface(int nu, int nv, const SurfaceFn& P, std::uint32_t material, const ColorFn& color = nullptr,
               glm::dvec2 uv_scale = glm::dvec2(1.0));

  /// A box, each side its own grid (subdivisions per metre, at least 1).
  void box(const glm::dvec3& lo, const glm::dvec3& hi, std::uint32_t material, double per_metre = 0.0,
           const ColorFn& color = nullptr);

  /// A tube of `radius` along the polyline `path`, ends open.
  void tube(const std::vector<glm::dvec3>& path, double radius, int segments, std::uint32_t material,
            const ColorFn& color = nullptr);

  meshprep::Mesh take() { return std::move(mesh_); }
  std::size_t face_count() const { return mesh_.face_count(); }

 private:
  meshprep::Mesh mesh_;
  std::uint32_t next_source_ = 0;
  bool colored_ = false;
};

/// Segment counts scaled by the scene's detail, never below `lo`.
inline int segs(double n, double detail, int lo) { return std::max(lo, static_cast<int>(std::lround(n * detail))); }

}  // namespace samples
