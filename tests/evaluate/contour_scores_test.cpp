// The boundary F-score and the truncated chamfer, on contour masks with
// answers worked out by hand (docs/metrics.md has the formulas).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "meshprep/algo/constants.h"
#include "projector/evaluate/silhouette.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

constexpr int W = 1024, H = 512;
constexpr double kPixelDeg = 360.0 / W;  // a pixel's width at the equator

struct Mask {
  std::vector<char> px = std::vector<char>(std::size_t(W) * H, 0);
  void set(int x, int y) { px[std::size_t(y) * W + ((x % W) + W) % W] = 1; }
};

/// A vertical run of 20 pixels in column x, straddling the equator.
void segment(Mask& m, int x) {
  for (int y = H / 2 - 10; y < H / 2 + 10; ++y) m.set(x, y);
}

/// A ring of pixels of radius r about (cx, cy).
void ring(Mask& m, double cx, double cy, double r) {
  for (int i = 0; i < 720; ++i) {
    const double a = 2 * meshprep::kPi * i / 720;
    m.set(int(std::floor(cx + r * std::cos(a))), int(std::floor(cy + r * std::sin(a))));
  }
}

}  // namespace

TEST(ContourScores, ASegmentShiftedByKPixelsMatchesAboveKAndNotBelow) {
  for (const int k : {1, 3, 5}) {  // all under the 2 deg cap (5 px: 1.76 deg)
    Mask dense, simple;
    segment(dense, 300);
    segment(simple, 300 + k);
    // Each pixel's nearest is the same row's, k pixels along: k x 360/W
    // degrees x cos(latitude), the latitude within 10 rows of the equator.
    const double lo = k * kPixelDeg * std::cos(10.0 * 180.0 / H * meshprep::kPi / 180.0), hi = k * kPixelDeg;
    const ContourScores above = contour_scores(dense.px, simple.px, W, H, hi * 1.01, 2.0);
    EXPECT_DOUBLE_EQ(above.recall, 1.0) << k;
    EXPECT_DOUBLE_EQ(above.precision, 1.0) << k;
    EXPECT_DOUBLE_EQ(above.f, 1.0) << k;
    const ContourScores below = contour_scores(dense.px, simple.px, W, H, lo * 0.99, 2.0);
    EXPECT_EQ(below.recall, 0.0) << k;
    EXPECT_EQ(below.precision, 0.0) << k;
    EXPECT_EQ(below.f, 0.0) << k;
    // Truncated chamfer: the distance itself under the cap, the cap above it.
    const ContourScores capped = contour_scores(dense.px, simple.px, W, H, 0.5, 2.0);
    EXPECT_GE(capped.chamfer_trunc_deg, lo - 1e-4) << k;
    EXPECT_LE(capped.chamfer_trunc_deg, hi + 1e-4) << k;
    EXPECT_NEAR(contour_scores(dense.px, simple.px, W, H, 0.5, 0.1).chamfer_trunc_deg, 0.1, 1e-12) << k;
    EXPECT_NEAR(capped.chamfer_trunc_deg, contour_chamfer_deg(dense.px, simple.px, W, H), 1e-9) << k;
  }
}

TEST(ContourScores, AFarExtraContourHalvesPrecisionAndIsCappedInTheChamfer) {
  Mask dense, simple;
  segment(dense, 300);
  segment(simple, 302);  // 2 px: 0.70 deg
  segment(simple, 500);  // 70 deg away: matched by nothing
  const ContourScores s = contour_scores(dense.px, simple.px, W, H, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_NEAR(s.f, 2 * 0.5 * 1.0 / 1.5, 1e-12);
  // dense -> simple: about 0.70 deg each; simple -> dense: half 0.70, half capped at 2.
  const double d = 2 * kPixelDeg;
  EXPECT_NEAR(s.chamfer_trunc_deg, 0.5 * (d + 0.5 * (d + 2.0)), 2e-3);
  // The plain chamfer is dominated by the far run (about 70 deg a pixel on its side).
  EXPECT_GT(contour_chamfer_deg(dense.px, simple.px, W, H), 15.0);
}

TEST(ContourScores, ACircleShiftedByKPixelsHasRecallOneAboveK) {
  for (const int k : {1, 2, 4}) {
    Mask dense, simple;
    ring(dense, 400.5, H / 2.0, 20);
    ring(simple, 400.5 + k, H / 2.0, 20);
    // Every pixel of a ring is within k pixels (and a little for the row's
    // latitude) of the shifted ring.
    const ContourScores s = contour_scores(dense.px, simple.px, W, H, (k + 0.6) * kPixelDeg, 2.0);
    EXPECT_DOUBLE_EQ(s.recall, 1.0) << k;
    EXPECT_DOUBLE_EQ(s.precision, 1.0) << k;
    // Well below a pixel only the pixels both rings share match.
    const ContourScores tight = contour_scores(dense.px, simple.px, W, H, 0.2 * kPixelDeg, 2.0);
    EXPECT_LT(tight.recall, 0.5) << k;
  }
}

TEST(ContourScores, EmptySidesAreDefined) {
  Mask none, some;
  segment(some, 10);
  const ContourScores both = contour_scores(none.px, none.px, W, H);
  EXPECT_EQ(both.f, 1.0);
  EXPECT_EQ(both.chamfer_trunc_deg, 0.0);
  const ContourScores extra = contour_scores(none.px, some.px, W, H, 0.5, 2.0);  // contours where dense has none
  EXPECT_EQ(extra.recall, 1.0);
  EXPECT_EQ(extra.precision, 0.0);
  EXPECT_EQ(extra.f, 0.0);
  EXPECT_EQ(extra.chamfer_trunc_deg, 2.0);
  const ContourScores lost = contour_scores(some.px, none.px, W, H, 0.5, 3.0);  // a vanished railing
  EXPECT_EQ(lost.recall, 0.0);
  EXPECT_EQ(lost.precision, 1.0);
  EXPECT_EQ(lost.chamfer_trunc_deg, 3.0);
}

TEST(ContourScores, TheSilhouetteReportHasThemPerViewpointAndAsMeans) {
  const meshprep::Mesh sphere = testutil::make_sphere(48, 24, 1.0);
  const Layout l = testutil::layout_of({{0, 0, 4}, {3, 0, 3}});
  SilhouetteOptions o;
  o.width = 512;
  const SilhouetteReport same = silhouette(sphere, sphere, l, o);
  ASSERT_EQ(same.viewpoints.size(), 2u);
  for (const auto& v : same.viewpoints) {
    EXPECT_EQ(v.contour_f, 1.0) << v;
    EXPECT_EQ(v.contour_chamfer_trunc_deg, 0.0) << v;
  }
  EXPECT_EQ(same.mean.contour_f, 1.0);
  // A coarser sphere: contours move, F falls below 1 at a tight tolerance.
  const meshprep::Mesh coarse = testutil::make_sphere(8, 4, 1.0);
  o.contour_tolerance_deg = 0.1;
  const SilhouetteReport moved = silhouette(sphere, coarse, l, o);
  EXPECT_LT(moved.mean.contour_f, 1.0);
  EXPECT_GT(moved.mean.contour_chamfer_trunc_deg, 0.0);
  EXPECT_LE(moved.mean.contour_chamfer_trunc_deg, moved.mean.contour_chamfer_deg + 1e-12);
  EXPECT_NEAR(moved.mean.contour_f, 0.5 * (moved.viewpoints[0].contour_f + moved.viewpoints[1].contour_f), 1e-12);
}
