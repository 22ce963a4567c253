// Shaded renders of a mesh from its materials: the stand-in for the film's
// offline renders (bake-reference), and the quick previews of reports.
// Deterministic simple lighting: a sun with shadow rays, a sky term and
// ambient occlusion (cosine-weighted rays from a per-pixel hash, so the
// output does not depend on the thread count), with supersampling.
#pragma once

#include "projector/image/image.h"
#include "projector/raytrace/camera.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/materials.h"

namespace projector {

/// Ambient occlusion's reach as a fraction of the scene's extent: a scene
/// read in other units shades the same.
constexpr double kAoDistancePerExtent = 1.0 / 50;

struct ShadeOptions {
  glm::dvec3 sun_direction = glm::normalize(glm::dvec3(0.45, 0.8, 0.35));  ///< towards the sun
  float sun = 0.9f;                                                        ///< sun strength
  float sky = 0.45f;                                                       ///< sky (ambient) strength
  int spp = 2;                                                             ///< samples per pixel along each axis
  int ao_rays = 4;  ///< ambient-occlusion rays a sample (0: none)
  /// Metres an occluder counts within; negative (the default):
  /// kAoDistancePerExtent x the scene's extent (RayScene::extent(): 1.49 m
  /// for the sample plaza's 74.5 m bounds).
  float ao_distance = -1.0f;
};

/// RGBA linear; alpha = 1 where the mesh is hit (the sky colour elsewhere).
Image render_shaded(const RayScene& scene, const MaterialSampler& materials, const Camera& cam,
                    const ShadeOptions& opt = {});

/// A pinhole camera looking from `eye` at `target` (for overviews).
Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, int width, int height, double vfov_deg);

}  // namespace projector
