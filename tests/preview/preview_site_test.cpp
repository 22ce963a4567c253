// The preview site's files: what site.json says of the layout and the depth
// maps, and the inputs it refuses (the browser test is tests/cli preview_in_browser).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "meshprep/io/mesh_io.h"
#include "projector/image/image.h"
#include "projector/preview/preview_site.h"
#include "projector/preview/site_files.h"
#include "projector/render/depth_map.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// A cube, two probes with 64 x 32 images, p1 with a u16 depth map file.
void write_scene(const testutil::ScratchDir& dir) {
  const meshprep::Mesh cube = testutil::make_cube();
  meshprep::write_mesh(cube, dir.path("cube.glb"));
  write_image(dir.path("a.exr"), Image(64, 32, 3, 0.5f));
  write_image(dir.path("b.exr"), Image(64, 32, 3, 0.25f));
  const RayScene scene(cube);
  const DepthMap d = bake_depth(scene, {0.5, 0.5, 3}, DepthKind::LatLong, 256);
  write_depth_map(dir.path("b_depth.png"), d, DepthEncoding::U16);
  testutil::write_text(dir.path("layout.json"), R"({"version": 1, "global_probe": "p1", "probes": [
    {"name": "p0", "position": [0.5, 0.5, 4], "color": "a.exr", "weight": 2,
     "volumes": [{"min": [-1, -1, -1], "max": [2, 2, 5], "weight": 3}]},
    {"name": "p1", "position": [0.5, 0.5, 3], "color": "b.exr", "depth": "b_depth.png"}]})");
}

}  // namespace

TEST(PreviewSite, SiteJsonHoldsTheLayoutTheDepthMapsAndTheirErrors) {
  testutil::ScratchDir dir;
  write_scene(dir);
  PreviewOptions o;
  o.depth_res = 256;  // p0's map is baked at the size of p1's file
  const PreviewSite s = write_preview(dir.path("cube.glb"), dir.path("layout.json"), dir.path("site"), o);
  EXPECT_EQ(s.probes, 2u);
  EXPECT_EQ(s.depth_width, 256);
  EXPECT_EQ(s.depth_height, 128);
  EXPECT_EQ(s.depth_bytes, 2u * 256 * 128 * 4);
  const nlohmann::json j = nlohmann::json::parse(testutil::read_text(dir.path("site/site.json")));
  EXPECT_EQ(j["global_probe"], 1);
  EXPECT_EQ(j["probes"][0]["weight"], 2.0);
  EXPECT_EQ(j["probes"][0]["volumes"][0]["weight"], 3.0);
  EXPECT_EQ(j["probes"][0]["encoding"], "f32");
  EXPECT_NEAR(j["probes"][0]["relative_error"].get<double>(), 1e-6, 1e-12);
  EXPECT_EQ(j["probes"][1]["encoding"], "u16");
  const DepthMap u16 = read_depth_map(dir.path("b_depth.png"));
  EXPECT_NEAR(j["probes"][1]["relative_error"].get<double>(), encoding_relative_error(u16, 1.0f), 1e-7);
  // The depth file is the map's values as decoded, float32, +inf kept.
  const std::string bytes = testutil::read_text(dir.path("site/depth/1.f32"));
  ASSERT_EQ(bytes.size(), u16.distance.size() * 4);
  std::vector<float> got(u16.distance.size());
  std::memcpy(got.data(), bytes.data(), bytes.size());
  EXPECT_EQ(got, u16.distance);
  EXPECT_TRUE(std::any_of(got.begin(), got.end(), [](float v) { return std::isinf(v); }));
  // Every site file written as built in.
  for (const SiteFile& f : site_files())
    EXPECT_EQ(testutil::read_text(dir.path("site/" + std::string(f.path))), std::string(f.text)) << f.path;
  EXPECT_GE(site_files().size(), 7u);
}

TEST(PreviewSite, ProbesWithoutImagesOrOfOtherSizesAreInputErrors) {
  testutil::ScratchDir dir;
  write_scene(dir);
  write_image(dir.path("b.exr"), Image(128, 64, 3, 0.25f));
  testutil::expect_input_error([&] { write_preview(dir.path("cube.glb"), dir.path("layout.json"), dir.path("s1")); },
                               dir.path("b.exr"), "is 128 x 64, not the first probe's 64 x 32");
  testutil::write_text(dir.path("bare.json"), R"({"version": 1, "probes": [{"name": "q", "position": [0, 0, 4]}]})");
  testutil::expect_input_error([&] { write_preview(dir.path("cube.glb"), dir.path("bare.json"), dir.path("s2")); },
                               dir.path("bare.json"), "probe q has no colour image");
  write_image(dir.path("b.exr"), Image(64, 32, 3, 0.25f));
  // p0 baked at 2048 against p1's 256 file: the maps differ in size.
  testutil::expect_input_error([&] { write_preview(dir.path("cube.glb"), dir.path("layout.json"), dir.path("s3")); },
                               dir.path("b_depth.png"), "differs in kind or size");
}
