// Embree scene: distances, faces and normals on analytic geometry, also far
// from the origin where float alone loses centimetres.
#include <gtest/gtest.h>

#include "projector/ray_scene.h"
#include "test_util.h"

using namespace projector;

TEST(RayScene, HitsTheCubeAtTheRightDistanceAndNormal) {
  const meshprep::Mesh cube = testutil::make_cube(glm::dvec3(-1.0), 2.0);
  const RayScene s(cube);
  const Hit h = s.intersect({0, 0, 5}, {0, 0, -1});
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 4.0f, 1e-5f);
  EXPECT_NEAR(h.normal.z, 1.0f, 1e-6f);  // the outward normal of the +Z side
  EXPECT_FALSE(s.intersect({0, 0, 5}, {0, 0, 1}).hit());
  EXPECT_TRUE(s.occluded({0, 0, 5}, {0, 0, -1}, 0.0f, 10.0f));
  EXPECT_FALSE(s.occluded({0, 0, 5}, {0, 0, -1}, 0.0f, 3.9f));
}

TEST(RayScene, FarFromOriginKeepsMillimetres) {
  // At 5e6 m a float step is 0.5 m: without the rebase this would fail.
  const glm::dvec3 base(5e6, 3.0, -2e6);
  const meshprep::Mesh cube = testutil::make_cube(base, 0.1);
  const RayScene s(cube);
  const Hit h = s.intersect(base + glm::dvec3(0.05, 0.05, 1.0), {0, 0, -1});
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 0.9f, 1e-4f);
}

TEST(RayScene, SharedEdgesDoNotLeak) {
  // Rays aimed exactly at the diagonal of a grid's quads always hit.
  const meshprep::Mesh grid = testutil::make_grid(8, 8.0);
  const RayScene s(grid);
  int misses = 0;
  for (int i = 0; i <= 80; ++i) {
    const double t = i / 10.0;
    if (!s.intersect({t, 2.0, t}, {0, -1, 0}).hit()) ++misses;              // on the diagonals
    if (!s.intersect({std::floor(t), 2.0, t}, {0, -1, 0}).hit()) ++misses;  // on grid lines
  }
  // Only rays exactly on the outer border may miss.
  EXPECT_LE(misses, 4);
}
