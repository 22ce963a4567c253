// Probe layouts per CONTRACT.md: defaults, paths, and every contract error.
#include <gtest/gtest.h>

#include <sstream>

#include "projector/scene/layout.h"
#include "tests/test_util.h"

using namespace projector;
using testutil::ScratchDir;

namespace {
std::string probe(const std::string& name, const std::string& extra = "") {
  return R"({"name":")" + name + R"(","position":[0,1.7,0])" + extra + "}";
}
std::string layout_with(const std::string& probes, const std::string& extra = "") {
  return R"({"version":1,"probes":[)" + probes + "]" + extra + "}";
}
}  // namespace

TEST(Layout, ContractExampleReadsWithDefaultsAndResolvedPaths) {
  ScratchDir dir;
  testutil::write_text(dir.path("l.json"), R"({
    "version": 1,
    "probes": [
      { "name": "p0", "position": [0.0, 1.7, 0.0], "weight": 1.0, "color": "images/p0.exr", "depth": "depth/p0.exr",
        "volumes": [ { "min": [-5, 0, -5], "max": [5, 3, 5], "weight": 2.0 } ] },
      { "name": "p1", "position": [3.0, 1.7, 0.0] }
    ],
    "global_probe": "p0",
    "fallback_color": [0.5, 0.5, 0.5],
    "views": [ [2.0, 1.6, -3.0] ],
    "walk_volumes": [ { "min": [-8, 1.2, -8], "max": [8, 2.0, 8] } ]
  })");
  const Layout l = read_layout(dir.path("l.json"));
  ASSERT_EQ(l.probes.size(), 2u);
  EXPECT_EQ(l.probes[0].color, dir.path("images/p0.exr"));
  EXPECT_DOUBLE_EQ(l.probes[0].volumes[0].weight, 2.0);
  std::ostringstream v;
  v << l.probes[0].volumes[0];
  EXPECT_EQ(v.str(), "Volume[(-5, 0, -5) .. (5, 3, 5), weight 2]");
  EXPECT_DOUBLE_EQ(l.probes[1].weight, 1.0);
  EXPECT_TRUE(l.probes[1].color.empty());
  EXPECT_EQ(l.global_probe, "p0");
  ASSERT_EQ(l.views.size(), 1u);
  EXPECT_EQ(l.viewing_region().size(), 1u);
  EXPECT_DOUBLE_EQ(l.viewing_region()[0].min.y, 1.2);
}

TEST(Layout, ViewingRegionDefaultsToProbesBoxGrownHalfAMetre) {
  ScratchDir dir;
  testutil::write_text(dir.path("l.json"), layout_with(probe("a") + "," + R"({"name":"b","position":[4,1.7,2]})"));
  const auto r = read_layout(dir.path("l.json")).viewing_region();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].min, glm::dvec3(-0.5, 1.2, -0.5));
  EXPECT_EQ(r[0].max, glm::dvec3(4.5, 2.2, 2.5));
}

TEST(Layout, WriteThenReadIsTheSame) {
  ScratchDir dir;
  Layout l;
  Probe p;
  p.name = "x";
  p.position = {1.25, 1.7, -3};
  p.color = dir.path("img/x.exr");
  p.scene_depth = dir.path("scene/x.exr");
  l.probes.push_back(p);
  l.views = {{1, 2, 3}};
  l.fallback_color = glm::dvec3(0.25);
  write_layout(dir.path("out.json"), l);
  const Layout r = read_layout(dir.path("out.json"));
  EXPECT_EQ(r.probes[0].position, p.position);
  EXPECT_EQ(r.probes[0].color, p.color);
  EXPECT_EQ(r.probes[0].scene_depth, p.scene_depth);
  EXPECT_TRUE(r.probes[0].depth.empty());
  EXPECT_EQ(*r.fallback_color, glm::dvec3(0.25));
  EXPECT_NE(testutil::read_text(dir.path("out.json")).find("\"img/x.exr\""), std::string::npos);
  EXPECT_NE(testutil::read_text(dir.path("out.json")).find("\"scene_depth\": \"scene/x.exr\""), std::string::npos);
  // Scaled, a layout's depth maps no longer hold: both kinds are dropped.
  EXPECT_TRUE(scaled_and_moved(r, 2.0, glm::dvec3(0)).probes[0].scene_depth.empty());
}

class LayoutError : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(LayoutError, IsAnInputError) {
  ScratchDir dir;
  const std::string p = dir.path("bad.json");
  testutil::write_text(p, GetParam().first);
  testutil::expect_input_error([&] { read_layout(p); }, p, GetParam().second);
}

INSTANTIATE_TEST_SUITE_P(
    Contract, LayoutError,
    ::testing::Values(std::make_pair(layout_with(probe("a"), R"(,"colour":[1,1,1])"), "unknown field 'colour'"),
                      std::make_pair(layout_with(probe("a", R"(,"fov":90)")), "unknown field 'fov'"),
                      std::make_pair(layout_with(R"({"position":[0,0,0]})"), "has no name"),
                      std::make_pair(layout_with(R"({"name":"a"})"), "has no position"),
                      std::make_pair(layout_with(probe("a") + "," + probe("a")), "a second probe named 'a'"),
                      std::make_pair(layout_with(probe("a", R"(,"weight":1e999)")), "number overflow"),
                      std::make_pair(layout_with(R"({"name":"a","position":[0,"1",0]})"), "must be a number"),
                      std::make_pair(layout_with(R"({"name":"a","position":[0,1]})"), "array of 3 numbers"),
                      std::make_pair(layout_with(probe("a"), R"(,"global_probe":"zz")"), "no probe is named 'zz'"),
                      std::make_pair(layout_with(probe("a"), R"(,"walk_volumes":[{"min":[1,1,1],"max":[0,0,0]}])"),
                                     "min is above max"),
                      std::make_pair(std::string(R"({"probes":[]})"), "missing 'version'"),
                      std::make_pair(std::string(R"({"version":2,"probes":[]})"), "must be 1"),
                      std::make_pair(std::string("{not json"), "not valid JSON"),
                      std::make_pair(std::string("[]"), "must be an object")));

TEST(Layout, MissingFile) {
  testutil::expect_input_error([] { read_layout("/nonexistent/l.json"); }, "/nonexistent/l.json", "no such file");
}
