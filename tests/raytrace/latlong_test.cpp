// The lat-long convention of CONTRACT.md, at the centre, poles and seam.
#include <gtest/gtest.h>

#include <cmath>

#include "projector/raytrace/latlong.h"

using namespace projector;

TEST(LatLong, ContractDirections) {
  const int W = 64, H = 32;
  // The image centre looks down -Z.
  const glm::dvec3 c = latlong_direction(W / 2.0, H / 2.0, W, H);
  EXPECT_NEAR(c.z, -1.0, 1e-12);
  // The top edge is straight up, the bottom straight down.
  EXPECT_NEAR(latlong_direction(3.0, 0.0, W, H).y, 1.0, 1e-12);
  EXPECT_NEAR(latlong_direction(3.0, H, W, H).y, -1.0, 1e-12);
  // The left and right edges meet at +Z.
  EXPECT_NEAR(latlong_direction(0.0, H / 2.0, W, H).z, 1.0, 1e-12);
  EXPECT_NEAR(latlong_direction(W, H / 2.0, W, H).z, 1.0, 1e-12);
  // A quarter to the right of centre is +X (lon = +pi/2).
  EXPECT_NEAR(latlong_direction(0.75 * W, H / 2.0, W, H).x, 1.0, 1e-12);
  // Pixel centre formula of the contract for pixel (i, j).
  const int i = 5, j = 7;
  const double lon = 2 * M_PI * (i + 0.5) / W - M_PI, lat = M_PI / 2 - M_PI * (j + 0.5) / H;
  const glm::dvec3 d = latlong_direction(i + 0.5, j + 0.5, W, H);
  EXPECT_NEAR(d.x, std::cos(lat) * std::sin(lon), 1e-12);
  EXPECT_NEAR(d.y, std::sin(lat), 1e-12);
  EXPECT_NEAR(d.z, -std::cos(lat) * std::cos(lon), 1e-12);
}

TEST(LatLong, RoundTripEverywhereIncludingPolesAndSeam) {
  const int W = 512, H = 256;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; i += 7) {
      const glm::dvec2 xy = latlong_coords(latlong_direction(i + 0.5, j + 0.5, W, H), W, H);
      ASSERT_NEAR(xy.x, i + 0.5, 1e-7) << i << "," << j;
      ASSERT_NEAR(xy.y, j + 0.5, 1e-7) << i << "," << j;
    }
}

TEST(LatLong, SeamWrapsIntoRange) {
  const int W = 100, H = 50;
  // Directions a hair either side of +Z land at the two ends, inside [0, W).
  const glm::dvec2 a = latlong_coords({1e-12, 0, 1}, W, H), b = latlong_coords({-1e-12, 0, 1}, W, H);
  EXPECT_GE(a.x, 0.0);
  EXPECT_LT(a.x, W);
  EXPECT_GE(b.x, 0.0);
  EXPECT_LT(b.x, W);
  EXPECT_NEAR(std::min(std::abs(a.x - b.x), W - std::abs(a.x - b.x)), 0.0, 1e-6);
  // Exactly +Z, and the poles, never produce NaN.
  for (const glm::dvec3 d :
       {glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 1e-300, 0)}) {
    const glm::dvec2 xy = latlong_coords(d, W, H);
    EXPECT_TRUE(std::isfinite(xy.x) && std::isfinite(xy.y));
    EXPECT_GE(xy.x, 0.0);
    EXPECT_LT(xy.x, W);
  }
  EXPECT_NEAR(latlong_coords({0, 1, 0}, W, H).y, 0.0, 1e-12);
  EXPECT_NEAR(latlong_coords({0, -1, 0}, W, H).y, H, 1e-12);
}

TEST(LatLong, SolidAnglesSumToTheSphereAndFollowTheRowWeight) {
  const int W = 256, H = 128;
  double total = 0;
  for (int j = 0; j < H; ++j) total += W * latlong_pixel_solid_angle(j, W, H);
  EXPECT_NEAR(total, 4 * M_PI, 1e-9);
  // The WS-PSNR row weight is proportional to the solid angle (to O(1/H^2)).
  const double ratio0 = latlong_pixel_solid_angle(H / 2, W, H) / latlong_row_weight(H / 2, H);
  for (int j : {0, 1, 10, 40, 127}) {
    EXPECT_NEAR(latlong_pixel_solid_angle(j, W, H) / latlong_row_weight(j, H) / ratio0, 1.0, 1e-3) << j;
  }
  EXPECT_NEAR(latlong_row_weight(0, H), std::cos((0.5 - H / 2.0) * M_PI / H), 1e-15);
}
