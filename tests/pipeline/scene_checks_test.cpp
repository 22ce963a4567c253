// The checks every art-drop scene gets: probe images, probe placement and
// coverage, on a ground with a wall across it (analytic answers).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "meshprep/algo/closest_point.h"
#include "meshprep/algo/sphere_points.h"
#include "projector/image/image.h"
#include "projector/pipeline/scene_checks.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// A 20 x 20 m ground (y = 0, x and z in [0, 20]) and a closed wall 1 m
/// thick, 4 m high, across it from z = 2 to 18 at x = 9.5 .. 10.5.
meshprep::Mesh walled_ground() {
  meshprep::Mesh m = testutil::make_grid(20, 20.0);
  const glm::dmat4 xf =
      glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(9.5, 0.0, 2.0)), glm::dvec3(1.0, 4.0, 16.0));
  m.append(testutil::make_cube(), xf, static_cast<std::uint32_t>(m.face_count()));
  return m;
}

/// Probes at `positions`; a walk volume over the ground at eye height.
Layout walled_layout(std::initializer_list<glm::dvec3> positions) {
  Layout l = testutil::layout_of(positions);
  l.walk_volumes.push_back({{1, 1.5, 3}, {19, 1.7, 17}, 1.0});
  return l;
}

}  // namespace

TEST(ClosestPoint, FaceEdgeCornerAndDegenerateTriangles) {
  const glm::dvec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_EQ(meshprep::closest_point_on_triangle({0.5, 0.5, 3}, a, b, c), glm::dvec3(0.5, 0.5, 0));  // face
  EXPECT_EQ(meshprep::closest_point_on_triangle({1, -1, 1}, a, b, c), glm::dvec3(1, 0, 0));         // edge ab
  EXPECT_EQ(meshprep::closest_point_on_triangle({-1, -1, 0}, a, b, c), a);                          // corner
  EXPECT_EQ(meshprep::closest_point_on_triangle({3, -1, 0}, a, b, c), b);
  const glm::dvec3 q = meshprep::closest_point_on_triangle({2, 2, 0}, a, b, c);  // edge bc
  EXPECT_NEAR(q.x, 1.0, 1e-12);
  EXPECT_NEAR(q.y, 1.0, 1e-12);
  // Collinear corners: the nearest point of the segment they span.
  const glm::dvec3 d = meshprep::closest_point_on_triangle({1.5, 1, 0}, a, b, glm::dvec3(1, 0, 0));
  EXPECT_NEAR(glm::length(d - glm::dvec3(1.5, 0, 0)), 0.0, 1e-12);
}

TEST(SpherePoints, UnitAndBalanced) {
  const auto d = meshprep::fibonacci_sphere(200);
  ASSERT_EQ(d.size(), 200u);
  glm::dvec3 sum(0.0);
  for (const auto& v : d) {
    EXPECT_NEAR(glm::length(v), 1.0, 1e-12);
    sum += v;
  }
  EXPECT_LT(glm::length(sum) / 200.0, 0.01);
  EXPECT_TRUE(meshprep::fibonacci_sphere(0).empty());
}

TEST(SceneChecks, SurroundingsAreExactClearanceAndInsideByBackFaces) {
  const meshprep::Mesh cube = testutil::make_cube();
  const Layout l = testutil::layout_of({{0.5, 0.5, 4}});
  const SceneChecker checker(cube, l);
  const PointSurroundings above = checker.surroundings({0.5, 0.5, 2.25});
  EXPECT_DOUBLE_EQ(above.clearance, 1.25) << above;
  EXPECT_FALSE(above.inside) << above;
  EXPECT_LT(above.hits, above.rays / 2) << above;  // only the rays towards the cube hit
  const PointSurroundings in = checker.surroundings({0.3, 0.5, 0.5});
  EXPECT_TRUE(in.inside) << in;
  EXPECT_EQ(in.back_hits, in.rays) << in;
  EXPECT_NEAR(in.clearance, 0.3, 1e-12) << in;
  // Corner region: the distance to the corner itself.
  EXPECT_NEAR(checker.surroundings({2, 2, 2}).clearance, std::sqrt(3.0), 1e-12);
  std::ostringstream s;
  s << in << " " << SceneCheckOptions{};
  EXPECT_NE(s.str().find("inside"), std::string::npos) << s.str();
}

TEST(SceneChecks, ProbeImagesMustBeReadableTwoToOneFiniteAndOfOneSize) {
  testutil::ScratchDir dir;
  write_image(dir.path("good.exr"), Image(64, 32, 3, 0.5f));
  write_image(dir.path("wide.exr"), Image(60, 32, 3, 0.5f));
  Image nan(64, 32, 3, 0.5f);
  nan.at(5, 7)[1] = std::numeric_limits<float>::quiet_NaN();
  write_image(dir.path("nan.exr"), nan);
  write_image(dir.path("big.exr"), Image(128, 64, 3, 0.5f));
  testutil::write_text(dir.path("broken.exr"), "not an image");
  const meshprep::Mesh cube = testutil::make_cube();
  Layout l = testutil::layout_of({{0.5, 0.5, 4}, {0.5, 0.5, 5}, {0.5, 0.5, 6}, {0.5, 0.5, 7}, {0.5, 0.5, 8}});
  const char* files[] = {"good.exr", "wide.exr", "nan.exr", "big.exr", "broken.exr"};
  for (int i = 0; i < 5; ++i) l.probes[std::size_t(i)].color = dir.path(files[i]);
  const DropCheck c = SceneChecker(cube, l).probe_images();
  EXPECT_EQ(c.code, "probe_image");
  EXPECT_EQ(c.status, CheckStatus::Fail);
  EXPECT_EQ(c.value, 4.0) << c.message;
  for (const char* says : {"probe p1", "not 2:1", "probe p2", "a non-finite value (NaN) at pixel (5, 7)", "probe p3",
                           "128 x 64, probe p0's 64 x 32", "probe p4", "broken.exr"})
    EXPECT_NE(c.message.find(says), std::string::npos) << says << " in: " << c.message;
  EXPECT_EQ(c.message.find("probe p0 ("), std::string::npos) << c.message;
  // Only the good one: a pass that gives the size.
  l.probes.resize(1);
  const DropCheck ok = SceneChecker(cube, l).probe_images();
  EXPECT_EQ(ok.status, CheckStatus::Pass) << ok.message;
  EXPECT_NE(ok.message.find("64 x 32"), std::string::npos) << ok.message;
  // No images at all: nothing to project, a warning that says so.
  l.probes[0].color.clear();
  const DropCheck none = SceneChecker(cube, l).probe_images();
  EXPECT_EQ(none.status, CheckStatus::Warn);
  EXPECT_NE(none.message.find("1 of 1 probes name no colour image (p0)"), std::string::npos) << none.message;
}

TEST(SceneChecks, ProbesInsideAWallNearASurfaceOrOutsideTheWalkVolumesAreNamed) {
  const meshprep::Mesh m = walled_ground();
  const Layout l = walled_layout({{5, 1.6, 10}, {10, 1.6, 10}, {9.49, 1.6, 10}, {5, 3, 10}});
  const SceneChecker checker(m, l);
  EXPECT_NEAR(checker.min_clearance(), 0.002 * std::sqrt(20.0 * 20 + 4 * 4 + 20 * 20), 1e-9);
  const DropCheck c = checker.probe_placement();
  EXPECT_EQ(c.code, "probe_placement");
  EXPECT_EQ(c.status, CheckStatus::Fail);
  EXPECT_EQ(c.value, 3.0) << c.message;
  EXPECT_EQ(c.message.find("probe p0"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("probe p1 at (10, 1.6, 10) is inside a closed object"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("probe p2 at (9.49, 1.6, 10) is 0.01 m from a surface"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("probe p3 at (5, 3, 10) is outside every walk volume"), std::string::npos) << c.message;
  // Outside the walk volumes alone is a warning.
  const Layout high = walled_layout({{5, 1.6, 10}, {5, 3, 10}});
  const DropCheck w = SceneChecker(m, high).probe_placement();
  EXPECT_EQ(w.status, CheckStatus::Warn) << w.message;
  EXPECT_EQ(SceneChecker(m, walled_layout({{5, 1.6, 10}})).probe_placement().status, CheckStatus::Pass);
}

TEST(SceneChecks, CoverageFindsTheSideOfTheWallNoProbeSees) {
  const meshprep::Mesh m = walled_ground();
  // One probe west of the wall: what viewers see east of it, no probe does.
  const Layout west = walled_layout({{5, 1.6, 10}});
  const CoverageResult one = SceneChecker(m, west).coverage(0.02);
  EXPECT_EQ(one.check.code, "coverage");
  EXPECT_EQ(one.check.status, CheckStatus::Fail) << one.check.message;
  EXPECT_GT(one.check.value, 0.15) << one.check.message;
  EXPECT_GT(one.worst.x, 10.5) << "the worst viewpoint is east of the wall";
  EXPECT_GT(one.worst_fraction, 0.5);
  EXPECT_NE(one.check.message.find("add a probe"), std::string::npos) << one.check.message;
  ASSERT_EQ(one.picture.width, 512);
  // The picture shows uncovered surface red (straight down from the worst
  // viewpoint: the ground there, which the probe cannot see).
  const float* down = one.picture.at(256, 255);
  EXPECT_GT(down[0], 0.3f);
  EXPECT_LT(down[1], 0.25f * down[0]);
  // A second probe east of it: nearly all is seen.
  const CoverageResult two = SceneChecker(m, walled_layout({{5, 1.6, 10}, {15, 1.6, 10}})).coverage(0.02);
  EXPECT_EQ(two.check.status, CheckStatus::Pass) << two.check.message;
  EXPECT_LT(two.check.value, 0.01);
  EXPECT_EQ(two.viewpoints, one.viewpoints);
  EXPECT_GE(two.viewpoints, 12u) << "viewpoints inside the wall are skipped, the rest rendered";
}
