#include "projector/render/reproject.h"

#include <cmath>

namespace projector {

std::optional<glm::dvec3> reproject_on_ray(const DepthMap& scene_depth, const glm::dvec3& probe,
                                           const glm::dvec3& origin, const glm::dvec3& dir, double t0,
                                           const ReprojectOptions& opt) {
  // Distance from the probe minus what its map stores: < 0 in front of the
  // surface it sees, > 0 behind (+inf stored: always in front).
  auto behind = [&](double t) {
    const glm::dvec3 v = origin + t * dir - probe;
    const double d = glm::length(v);
    return d - double(scene_depth.lookup(glm::vec3(v / d)));
  };
  const double at_hit = behind(t0);
  const double dist = glm::length(origin + t0 * dir - probe);
  if (std::abs(at_hit) <= opt.agree * dist) return std::nullopt;
  const double lo = t0 * (1.0 - opt.range), hi = t0 * (1.0 + opt.range);
  double ta = lo, fa = behind(lo);
  for (int s = 1; s <= opt.steps; ++s) {
    double tb = lo + (hi - lo) * s / opt.steps;
    const double fb = behind(tb);
    if (fa < 0 && fb >= 0) {
      for (int it = 0; it < opt.bisections; ++it) {
        const double tm = 0.5 * (ta + tb);
        (behind(tm) < 0 ? ta : tb) = tm;
      }
      return origin + tb * dir;
    }
    ta = tb, fa = fb;
  }
  return std::nullopt;
}

}  // namespace projector
