// A quick shaded look at a mesh (base colour x sun with shadows + sky), for
// reports and the README. Deterministic whatever the thread count.
#pragma once

#include <glm/glm.hpp>

#include "projector/image.h"
#include "projector/ray_scene.h"

namespace projector {

struct PinholeCamera {
  glm::dvec3 position{0.0}, target{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
  double vfov_deg = 60.0;  ///< vertical field of view
  int width = 960, height = 540;
};

struct PreviewOptions {
  glm::dvec3 sun_direction = glm::normalize(glm::dvec3(0.45, 0.8, 0.35));  ///< towards the sun
  int spp = 2;  ///< samples per pixel along each axis (spp x spp, stratified)
};

/// 360 image (W x W/2) from `at`, RGBA linear; alpha = 1 where the mesh is hit.
Image render_preview_latlong(const RayScene& scene, const glm::dvec3& at, int width, const PreviewOptions& opt = {});

/// Pinhole image, RGBA linear.
Image render_preview_pinhole(const RayScene& scene, const PinholeCamera& cam, const PreviewOptions& opt = {});

}  // namespace projector
