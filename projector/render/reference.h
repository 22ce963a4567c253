// Shaded renders of a mesh from its materials: the stand-in for the film's
// offline renders (bake-reference), and the quick previews of reports.
// Deterministic simple lighting: a sun with shadow rays, a sky term and
// ambient occlusion (cosine-weighted rays from a per-pixel hash, so the
// output does not depend on the thread count), with supersampling.
#pragma once

#include "projector/raytrace/camera.h"
#include "projector/image/image.h"
#include "projector/render/materials.h"
#include "projector/raytrace/ray_scene.h"

namespace projector {

struct ShadeOptions {
  glm::dvec3 sun_direction = glm::normalize(glm::dvec3(0.45, 0.8, 0.35));  ///< towards the sun
  float sun = 0.9f;                                                        ///< sun strength
  float sky = 0.45f;                                                       ///< sky (ambient) strength
  int spp = 2;                                                             ///< samples per pixel along each axis
  int ao_rays = 4;           ///< ambient-occlusion rays a sample (0: none)
  float ao_distance = 1.5f;  ///< metres an occluder counts within
};

/// RGBA linear; alpha = 1 where the mesh is hit (the sky colour elsewhere).
Image render_shaded(const RayScene& scene, const MaterialSampler& materials, const Camera& cam,
                    const ShadeOptions& opt = {});

/// A pinhole camera looking from `eye` at `target` (for overviews).
Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, int width, int height, double vfov_deg);

}  // namespace projector
