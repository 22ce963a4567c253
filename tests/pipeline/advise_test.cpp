// Settings derived per scene: on scenes built to need them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "projector/image/image.h"
#include "projector/pipeline/advise.h"
#include "samples/sample_drop.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// A box of the given corners appended to `m`.
void add_box(meshprep::Mesh& m, const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dmat4 xf = glm::scale(glm::translate(glm::dmat4(1.0), lo), hi - lo);
  m.append(testutil::make_cube(), xf, static_cast<std::uint32_t>(m.face_count()));
}

/// A 40 x 40 m ground; a railing of 2 cm bars at x = 0 near probe "rail"; a
/// tall closed block hiding it from probe "hall" and "twin" (5 cm apart).
meshprep::Mesh railing_scene() {
  meshprep::Mesh m = testutil::make_grid(8, 40.0);
  for (auto& p : m.positions) p -= glm::dvec3(20, 0, 20);
  for (int i = 0; i < 9; ++i) add_box(m, {-0.01, 0, -2 + 0.5 * i}, {0.01, 1.0, -1.98 + 0.5 * i});
  add_box(m, {-0.01, 1.0, -2}, {0.01, 1.02, 2.02});
  add_box(m, {4, 0, -8}, {6, 6, 8});
  return m;
}

}  // namespace

TEST(Advise, AProbeBesideARailingNeedsAFinerDepthMapThanOneInTheOpen) {
  const meshprep::Mesh m = railing_scene();
  Layout l = testutil::layout_of({{0.5, 1.2, 0}, {12, 1.6, 0}, {12.05, 1.6, 0}});
  l.probes[0].name = "rail", l.probes[1].name = "hall", l.probes[2].name = "twin";
  l.walk_volumes.push_back({{-3, 1.5, -6}, {15, 1.7, 6}, 1.0});
  AdviseOptions o;
  o.errors_deg = {0.5};
  const Advice a = advise(m, nullptr, l, o);
  ASSERT_EQ(a.probes.size(), 3u);
  const ProbeAdvice& rail = a.probes[0];
  const ProbeAdvice& hall = a.probes[1];
  // A bar's thickness (area / (pi x diagonal): 0.0257 m for 2 x 2 cm x 1 m),
  // the bar that subtends least: the farthest one it sees.
  EXPECT_NEAR(rail.smallest_feature_m, 0.0257, 0.002) << a;
  EXPECT_GT(rail.feature_distance_m, 0.5) << a;
  EXPECT_LT(rail.feature_distance_m, 2.5) << a;
  EXPECT_GT(hall.smallest_feature_m, 0.5) << a;  // it sees the ground and the block only
  EXPECT_GT(rail.depth_res, hall.depth_res) << a;
  EXPECT_EQ(hall.depth_res, o.min_depth_res) << a;
  // 2 texels across the bar: 2 x 2 pi / W <= its angle.
  EXPECT_LE(2 * 2 * 3.14159265 / rail.depth_res, rail.smallest_feature_m / rail.feature_distance_m + 1e-9) << a;
  // A probe 5 cm from another adds almost nothing; the pair stays represented.
  const bool hall_or_twin = std::count(a.redundant_probes.begin(), a.redundant_probes.end(), "hall") +
                                std::count(a.redundant_probes.begin(), a.redundant_probes.end(), "twin") ==
                            1;
  EXPECT_TRUE(hall_or_twin) << a;
  EXPECT_LT(std::min(a.probes[1].unique_coverage, a.probes[2].unique_coverage), o.redundant_below) << a;
  EXPECT_EQ(std::count(a.redundant_probes.begin(), a.redundant_probes.end(), "rail"), 0) << a;
  ASSERT_EQ(a.faces_for_error.size(), 1u);
  EXPECT_GT(a.faces_for_error[0].faces, 0u);
  std::ostringstream s;
  s << a << " " << o;
  EXPECT_NE(s.str().find("rail:"), std::string::npos) << s.str();
}

TEST(Advise, TheCorridorNoProbeSeesIsWhereAProbeIsSuggested) {
  const samples::SampleScene hall = samples::build_hall_scene();
  AdviseOptions o;
  o.errors_deg = {};
  const Advice a = advise(hall.mesh, nullptr, hall.layout, o);
  EXPECT_GT(a.uncovered, 0.2) << a;
  ASSERT_FALSE(a.suggested_probes.empty()) << a;
  const SuggestedProbe& s = a.suggested_probes[0];
  // In the corridor (x beyond the hall's east wall at 6.3), and worth it.
  EXPECT_GT(s.position.x, 6.3) << a;
  EXPECT_GT(s.coverage_gain, 0.15) << a;
  const nlohmann::json j = advice_json(a);
  EXPECT_EQ(j["probes"].size(), 2u);
  EXPECT_EQ(j["suggested_probes"][0]["position"].size(), 3u);
  for (const char* key : {"name", "depth_res", "depth_encoding", "smallest_feature_m", "unique_coverage"})
    EXPECT_TRUE(j["probes"][0].contains(key)) << key;
}

TEST(Advise, ImagesWithFineDetailNeedTheirWidthAndSmoothOnesDoNot) {
  // Two probes 1 mm apart in a closed 10 m room, each with the same image:
  // leave one out, each is predicted from the other's image almost texel
  // for texel. Stripes 4 px apart in longitude are lost at a quarter of the
  // width (and blurred at half); a smooth gradient is not.
  meshprep::Mesh room;
  add_box(room, {-5, -1, -5}, {5, 4, 5});
  testutil::ScratchDir dir;
  auto advice_for = [&](const char* name, auto value) {
    Image im(256, 128, 3);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        for (int c = 0; c < 3; ++c) im.at(x, y)[c] = value(x, y);
    write_image(dir.path(name), im);
    Layout l = testutil::layout_of({{0, 1.6, 0}, {0.001, 1.6, 0}});
    for (Probe& p : l.probes) p.color = dir.path(name);
    AdviseOptions o;
    o.image_widths = 3;
    o.errors_deg = {};
    o.candidates = 0;
    o.coverage.coverage_viewpoints = 2;
    o.coverage.coverage_width = 64;
    o.feature_view_width = 128;
    return advise(room, nullptr, l, o).image;
  };
  const ImageAdvice stripes = advice_for("stripes.exr", [](int x, int) { return (x / 2) % 2 ? 0.8f : 0.2f; });
  ASSERT_EQ(stripes.steps.size(), 3u);
  EXPECT_EQ(stripes.steps[0].width, 256);
  EXPECT_EQ(stripes.steps[2].width, 64);
  EXPECT_GT(stripes.steps[0].ws_psnr_db, stripes.steps[1].ws_psnr_db + 3.0);
  EXPECT_GT(stripes.steps[1].ws_psnr_db, stripes.steps[2].ws_psnr_db);
  EXPECT_EQ(stripes.sufficient_width, 256);
  EXPECT_TRUE(stripes.still_improving);
  const ImageAdvice smooth = advice_for("smooth.exr", [](int x, int y) {
    return 0.5f + 0.2f * std::sin(float(2 * M_PI * x / 256.0)) * std::cos(float(M_PI * y / 128.0));
  });
  ASSERT_EQ(smooth.steps.size(), 3u);
  EXPECT_EQ(smooth.sufficient_width, 64) << smooth.steps[0].ws_psnr_db << " " << smooth.steps[2].ws_psnr_db;
  EXPECT_FALSE(smooth.still_improving);
  const nlohmann::json j = advice_json(Advice{{}, {}, {}, 0, {}, smooth, 0});
  EXPECT_EQ(j["image"]["sufficient_width"], 64);
  EXPECT_EQ(j["image"]["steps"].size(), 3u);
}
