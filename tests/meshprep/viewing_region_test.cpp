#include "meshprep/decimate/viewing_region.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/test_util.h"

namespace meshprep {
namespace {

TEST(ContourEyes, AWalkVolumeIsSampledOnAGridThatSharesTheWeightOfNine) {
  ViewingRegion r;
  r.points = {{0, 1.6, 0}, {3, 1.6, 0}};
  r.boxes = {{{-15, 1.2, -15}, {15, 2.0, 15}}};
  const ContourEyes e(r, 5.0);
  ASSERT_EQ(e.box_start.size(), 2u);
  EXPECT_EQ(e.box_start[0], 2u);
  EXPECT_EQ(e.size(), 2u + 7u * 1u * 7u);  // 30 m / 5 m + 1 a side; 0.8 m high: one layer, at mid-height
  double sum = 0;
  for (std::size_t i = e.box_start[0]; i < e.size(); ++i) {
    sum += e.weight[i];
    EXPECT_DOUBLE_EQ(e.y[i], 1.6);
    EXPECT_GE(e.x[i], -15.0);
    EXPECT_LE(e.x[i], 15.0);
  }
  EXPECT_NEAR(sum, 9.0, 1e-12);
  EXPECT_EQ(e.weight[0], 1.0);
  EXPECT_EQ(e.words(), 1u);
}

TEST(ContourEyes, FacingBitsEqualEachEyesOwnTestForPlanesMissingCuttingOrThroughTheEyes) {
  ViewingRegion r;
  r.points = {{0.5, 0.5, 0.5}, {-4, 1, 2}};
  r.boxes = {{{-10, 1, -10}, {10, 2, 10}}, {{20, 0, 20}, {21, 1, 60}}, {{-3, 0, -3}, {3, 6, 3}}};
  const ContourEyes e(r, 1.5);  // > 64 eyes: several words; the last box has layers in y
  ASSERT_GT(e.words(), 1u);
  testutil::Xorshift rng(7);
  auto rnd = [&] { return rng.uniform(); };
  for (int trial = 0; trial < 2000; ++trial) {
    // Planes through random points, some through the boxes, some far off;
    // a third axis-aligned, exactly through a layer of eyes (ties).
    // Others through an eye itself, or parallel to the grid's rows (no z)
    // or nearly along them (the rows are bisected).
    glm::dvec3 n(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
    if (trial % 3 == 0) n = glm::dvec3(0, 1, 0);
    if (trial % 5 == 1) n.z = 0;
    if (trial % 5 == 2) n.z = 50 * n.z;
    n = glm::normalize(n);
    glm::dvec3 a = trial % 3 == 0 ? glm::dvec3(0, 1.5, 0) : glm::dvec3(80 * rnd() - 40, 4 * rnd() - 1, 80 * rnd() - 20);
    if (trial % 7 == 3) a = e.eye(std::size_t(rnd() * double(e.size())) % e.size());
    std::vector<std::uint64_t> words(e.words(), 0);
    e.facing(n, a, words.data());
    for (std::size_t i = 0; i < e.size(); ++i) {
      const bool expect = glm::dot(n, e.eye(i)) < glm::dot(n, a);
      const bool got = (words[i / 64] >> (i % 64)) & 1;
      ASSERT_EQ(got, expect) << "trial " << trial << ", eye " << i;
    }
  }
}

TEST(ViewingRegion, DistanceIsToTheNearestPointOrBox) {
  ViewingRegion r;
  r.points = {{10, 0, 0}};
  r.boxes = {{{-1, -1, -1}, {1, 1, 1}}};
  EXPECT_DOUBLE_EQ(r.distance({0.5, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(r.distance({4, 0, 0}), 3.0);
  EXPECT_DOUBLE_EQ(r.distance({7, 0, 0}), 3.0);
  EXPECT_DOUBLE_EQ(r.distance2({10, 2, 0}), 4.0);
}

TEST(ViewingRegion, PrintsEveryPointAndBox) {
  ViewingRegion r;
  r.points = {{10, 0, 0}};
  r.boxes = {{{-1, -1, -1}, {1, 2, 3}}};
  std::ostringstream s;
  s << r;
  EXPECT_EQ(s.str(), "ViewingRegion[1 point (10, 0, 0), 1 box Box3[(-1, -1, -1) .. (1, 2, 3)]]");
  std::ostringstream e;
  e << ViewingRegion{};
  EXPECT_EQ(e.str(), "ViewingRegion[0 points, 0 boxes]");
}

TEST(ViewingRegion, ReachHoldsTheNearestPlaceAndThePointsSumAboveTheFloor) {
  ViewingRegion r;
  r.points = {{10, 0, 0}, {0, 0, 20}};
  r.boxes = {{{-1, -1, -1}, {1, 1, 1}}};
  // 3 m from the box, 6 m from the first point, 20.4 m from the second.
  const glm::dvec3 p(4, 0, 0);
  const ViewingRegion::Reach a = r.reach(p, 1.0);
  EXPECT_DOUBLE_EQ(a.nearest2, 9.0);
  EXPECT_NEAR(a.point_sum, 1.0 / (36.0 * 36.0) + 1.0 / ((16.0 + 400.0) * (16.0 + 400.0)), 1e-15);
  // Inside the box the floor holds; at a point, the point's term is the floor's.
  const ViewingRegion::Reach b = r.reach({10, 0, 0}, 4.0);
  EXPECT_DOUBLE_EQ(b.nearest2, 4.0);
  EXPECT_NEAR(b.point_sum, 1.0 / 16.0 + 1.0 / (500.0 * 500.0), 1e-15);
  EXPECT_DOUBLE_EQ(r.reach({0.5, 0, 0}, 0.25).nearest2, 0.25);
}

}  // namespace
}  // namespace meshprep
