// Reprojection along the viewer's ray by a probe's scene depth, with
// analytic answers: a true wall behind (or in front of) the mesh's, seen
// from a probe off to the side.
#include "projector/render/reproject.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "projector/raytrace/ray_scene.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// A 20 x 20 m wall in the plane z = `z`, facing +z.
meshprep::Mesh wall(double z) {
  meshprep::Mesh m = testutil::make_grid(4, 20.0);  // in y = 0, x and z in [0, 20]
  for (auto& p : m.positions) p = glm::dvec3(p.x - 10.0, p.z - 10.0, z);
  return m;
}

}  // namespace

TEST(Reproject, FindsWhereTheViewersRayMeetsTheWallTheProbeSees) {
  const glm::dvec3 probe(-1.5, 1.5, 3.0), eye(0.4, 1.5, 3.0);
  for (double true_z : {-0.15, 0.15}) {  // the true wall behind the mesh's (z = 0), then in front
    const RayScene scene(wall(true_z));
    const DepthMap map = bake_depth(scene, probe, DepthKind::LatLong, 2048);
    for (const glm::dvec3 target : {glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(-0.8, 2.0, 0.0), glm::dvec3(1.5, 0.5, 0.0)}) {
      const glm::dvec3 dir = glm::normalize(target - eye);
      const double t0 = glm::length(target - eye);  // the mesh's hit, on z = 0
      const std::optional<glm::dvec3> q = reproject_on_ray(map, probe, eye, dir, t0);
      ASSERT_TRUE(q.has_value()) << true_z;
      // The viewer's ray meets the true wall at z = true_z; a texel of a 2048 map at ~3 m is ~5 mm.
      const double t_true = (true_z - eye.z) / dir.z;
      EXPECT_NEAR(glm::length(*q - (eye + t_true * dir)), 0.0, 0.01) << true_z << " " << target.x;
    }
  }
}

TEST(Reproject, LeavesAPointTheMapAgreesWithAndFindsNothingOutOfRange) {
  const glm::dvec3 probe(-1.5, 1.5, 3.0), eye(0.4, 1.5, 3.0);
  const glm::dvec3 target(0.0, 1.0, 0.0), dir = glm::normalize(target - eye);
  const double t0 = glm::length(target - eye);
  // The mesh's own wall: nothing to move.
  EXPECT_FALSE(reproject_on_ray(bake_depth(RayScene(wall(0.0)), probe, DepthKind::LatLong, 1024), probe, eye, dir, t0));
  // The true wall 1 m behind: beyond +-10 % of the 3.2 m hit, so nothing; a range of 50 % finds it.
  const DepthMap far = bake_depth(RayScene(wall(-1.0)), probe, DepthKind::LatLong, 2048);
  EXPECT_FALSE(reproject_on_ray(far, probe, eye, dir, t0));
  ReprojectOptions wide;
  wide.range = 0.5;
  const std::optional<glm::dvec3> q = reproject_on_ray(far, probe, eye, dir, t0, wide);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->z, -1.0, 0.01);
  // Nothing stored (the probe sees past the whole span: sky): nothing found.
  DepthMap empty = far;
  std::fill(empty.distance.begin(), empty.distance.end(), std::numeric_limits<float>::infinity());
  EXPECT_FALSE(reproject_on_ray(empty, probe, eye, dir, t0, wide));
}
