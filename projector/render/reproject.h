// Where a probe's image shows the surface a viewer's ray meets: the
// low-poly mesh puts the hit at t0 on the ray, but the probe's image was
// rendered from the dense scene, whose depth from the probe (its scene
// depth map) places the true surface elsewhere. Along the ray near t0 the
// point passes from in front of what the probe's map stores (the probe
// sees past it) to behind it; where it crosses, the probe's image shows
// the surface the viewer's ray meets, and the lookup there is free of the
// mesh's parallax error (depth-image-based reprojection, one map a probe).
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "projector/render/depth_map.h"

namespace projector {

/// The largest search range the programs accept (from 0).
inline constexpr double kMaxReprojectRange = 0.9;

struct ReprojectOptions {
  double range = 0.1;   ///< the search spans t0 (1 - range) .. t0 (1 + range)
  int steps = 24;       ///< samples of the span, then bisection
  int bisections = 6;   ///< each halves the crossing's bracket
  double agree = 0.01;  ///< no search when the map agrees at t0 within this fraction of the distance
};

/// The point on `origin + t dir` (unit dir) nearest the viewer in the
/// span where it crosses from in front of `scene_depth` (seen from
/// `probe`) to behind it; nothing when the map already agrees at t0, or
/// when no crossing is in the span (the probe sees past the whole span,
/// or something the mesh lacks hides all of it). The map is read by
/// nearest texel (DepthMap::lookup), so the point is within a texel of the
/// surface the probe sees.
std::optional<glm::dvec3> reproject_on_ray(const DepthMap& scene_depth, const glm::dvec3& probe,
                                           const glm::dvec3& origin, const glm::dvec3& dir, double t0,
                                           const ReprojectOptions& opt = {});

}  // namespace projector
