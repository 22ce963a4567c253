// Embree scene: distances, faces and normals on analytic geometry, also far
// from the origin where float alone loses centimetres.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "projector/raytrace/ray_scene.h"
#include "tests/test_util.h"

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

TEST(RayScene, PacketsHitWhatSingleRaysHit) {
  // A sphere inside a cube, 1e6 m from the origin, traced from inside the
  // cube in packets of 16 (and a last partial one: 1000 rays a row), from
  // one origin and from many, with a near and a far limit: every ray hits
  // what the same ray alone hits, at the same distance, but for which of
  // two faces on a shared edge.
  const glm::dvec3 base(1e6, -2e5, 3e5);
  meshprep::Mesh m = testutil::make_cube(base - glm::dvec3(5.0), 10.0);
  meshprep::Mesh sphere = testutil::make_sphere(32, 16, 1.0);
  for (auto& p : sphere.positions) p += base + glm::dvec3(2, 0, 0);
  m.append(sphere, glm::dmat4(1.0), static_cast<std::uint32_t>(m.face_count()));
  const RayScene s(m);
  const int W = 1000, H = 40;
  std::size_t hits = 0, other_face = 0;
  for (const bool many : {false, true})
    for (const float tfar : {std::numeric_limits<float>::infinity(), 4.0f})
      for (int y = 0; y < H; ++y) {
        std::vector<glm::dvec3> org(W), dir(W);
        for (int x = 0; x < W; ++x) {
          const double phi = 2 * M_PI * (x + 0.5) / W, theta = M_PI * (y + 0.5) / H;
          dir[x] = {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
          org[x] = base + (many ? glm::dvec3(0.001 * x, -0.5, 0.002 * y) : glm::dvec3(0.0));
        }
        std::vector<Hit> packed(W);
        if (many)
          s.intersect(org.data(), dir.data(), W, packed.data(), 0.5f, tfar);
        else
          s.intersect(org[0], dir.data(), W, packed.data(), 0.5f, tfar);
        for (int x = 0; x < W; ++x) {
          const Hit one = s.intersect(org[x], dir[x], 0.5f, tfar);
          ASSERT_EQ(one.hit(), packed[x].hit()) << "ray " << x << " of row " << y;
          if (!one.hit()) continue;
          ++hits;
          EXPECT_FLOAT_EQ(one.t, packed[x].t);
          if (one.face != packed[x].face) {
            ++other_face;  // a tie: the same distance (above)
          } else {
            EXPECT_EQ(one.u, packed[x].u);
            EXPECT_EQ(one.v, packed[x].v);
          }
        }
      }
  EXPECT_GT(hits, std::size_t(W) * H * 2);                                    // the far limit cuts the cube's faces off
  s.intersect(static_cast<const glm::dvec3*>(nullptr), nullptr, 0, nullptr);  // no rays: nothing read or written
  EXPECT_LT(other_face, hits / 1000);
}
