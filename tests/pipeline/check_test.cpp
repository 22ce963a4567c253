// The art-drop manifest and the per-scene verdicts of `panoprep check`.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

#include "meshprep/io/mesh_io.h"
#include "projector/image/image.h"
#include "projector/pipeline/check.h"
#include "projector/scene/layout.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

const char* kLayout = R"({"version": 1, "probes": [{"name": "p0", "position": [0.5, 0.5, 4], "color": "p0.exr"}]})";

/// The checks of the scene's budgets (not the ones every scene gets).
std::vector<DropCheck> budget_checks(const SceneVerdict& v) {
  std::vector<DropCheck> out;
  for (const DropCheck& c : v.checks)
    if (c.code != "probe_image" && c.code != "probe_placement" && c.code != "coverage") out.push_back(c);
  return out;
}

/// A drop of cubes: dense.glb (a cube tessellated 4 x 4 a side, 192 faces),
/// simple.glb (the same cube in 12 faces) and layout.json, in `dir`.
void write_drop(const testutil::ScratchDir& dir) {
  const meshprep::Mesh cube = testutil::make_cube();
  meshprep::write_mesh(cube, dir.path("simple.glb"));
  // Dense: every face of the cube split in 16 by midpoint subdivision twice.
  meshprep::Mesh dense = cube;
  for (int round = 0; round < 2; ++round) {
    meshprep::Mesh next;
    next.positions = dense.positions;
    for (const auto& f : dense.faces) {
      const std::uint32_t base = static_cast<std::uint32_t>(next.positions.size());
      for (int k = 0; k < 3; ++k)
        next.positions.push_back(0.5 * (dense.positions[f[k]] + dense.positions[f[(k + 1) % 3]]));
      const std::uint32_t ab = base, bc = base + 1, ca = base + 2;
      next.faces.insert(next.faces.end(), {{f.x, ab, ca}, {ab, f.y, bc}, {ca, bc, f.z}, {ab, bc, ca}});
    }
    next.face_source.resize(next.faces.size());
    dense = next;
  }
  meshprep::write_mesh(dense, dir.path("dense.glb"));
  testutil::write_text(dir.path("layout.json"), kLayout);
  write_image(dir.path("p0.exr"), Image(64, 32, 3, 0.5f));
}

}  // namespace

TEST(ArtDrop, ManifestPathsResolveAndSceneBudgetsOverrideTheDrops) {
  testutil::ScratchDir dir;
  testutil::write_text(dir.path("drop.json"), R"({"version": 1,
    "budgets": {"max_faces": 100, "max_wrong_surface": 0.02},
    "scenes": [{"name": "a", "dense": "dense.glb", "simple": "sub/simple.glb", "layout": "layout.json",
                "budgets": {"max_faces": 12, "min_ws_psnr_db": 30}},
               {"name": "b", "dense": "/abs/d.glb", "simple": "s.glb", "layout": "l.json"}]})");
  const Manifest m = read_manifest(dir.path("drop.json"));
  ASSERT_EQ(m.scenes.size(), 2u);
  EXPECT_EQ(m.scenes[0].simple, (dir.dir() / "sub" / "simple.glb").string());
  EXPECT_EQ(m.scenes[1].dense, "/abs/d.glb");
  EXPECT_EQ(m.scenes[0].budgets.max_faces.value(), 12.0);
  EXPECT_EQ(m.scenes[0].budgets.max_wrong_surface.value(), 0.02);
  EXPECT_EQ(m.scenes[0].budgets.min_ws_psnr_db.value(), 30.0);
  EXPECT_FALSE(m.scenes[0].budgets.max_fallback_fraction.has_value());
  EXPECT_EQ(m.scenes[1].budgets.max_faces.value(), 100.0);
  EXPECT_FALSE(m.scenes[1].budgets.min_ws_psnr_db.has_value());
  std::ostringstream a, none;
  a << m.scenes[0];
  EXPECT_EQ(a.str(), "DropScene[a: dense " + m.scenes[0].dense + ", simple " + m.scenes[0].simple + ", layout " +
                         m.scenes[0].layout + ", Budgets[max_faces 12, max_wrong_surface 0.02, min_ws_psnr_db 30]]");
  none << Budgets{};
  EXPECT_EQ(none.str(), "Budgets[none]");
}

TEST(ArtDrop, MalformedManifestsAreInputErrorsNamingTheField) {
  testutil::ScratchDir dir;
  const std::string scene = R"({"name": "a", "dense": "d.glb", "simple": "s.glb", "layout": "l.json"})";
  const std::pair<std::string, std::string> cases[] = {
      {R"({"version": 2, "scenes": [)" + scene + "]}", "version: must be 1"},
      {R"({"version": 1, "scenes": []})", "scenes: missing, not an array, or empty"},
      {R"({"version": 1, "budget": {}, "scenes": [)" + scene + "]}", "manifest: unknown field 'budget'"},
      {R"({"version": 1, "budgets": {"max_face": 3}, "scenes": [)" + scene + "]}", "budgets: unknown field 'max_face'"},
      {R"({"version": 1, "budgets": {"max_faces": -1}, "scenes": [)" + scene + "]}",
       "budgets.max_faces: must not be negative"},
      {R"({"version": 1, "scenes": [{"name": "a", "dense": "d.glb", "simple": "s.glb"}]})", "scenes[0]: has no layout"},
      {R"({"version": 1, "scenes": [)" + scene + "," + scene + "]}", "scenes[1].name: a second scene named 'a'"},
      {"{not json", "not valid JSON"},
  };
  for (const auto& [text, problem] : cases) {
    testutil::write_text(dir.path("m.json"), text);
    testutil::expect_input_error([&] { read_manifest(dir.path("m.json")); }, dir.path("m.json"), problem);
  }
}

TEST(ArtDrop, BudgetsPassWarnWithinTenPercentAndFail) {
  testutil::ScratchDir dir;
  write_drop(dir);
  DropScene s{"cube", dir.path("dense.glb"), dir.path("simple.glb"), dir.path("layout.json"), {}};
  auto status_for = [&](double max_faces) {
    s.budgets.max_faces = max_faces;
    const SceneVerdict v = check_scene(s, {});
    EXPECT_EQ(budget_checks(v).size(), 1u);
    EXPECT_EQ(v.checks[0].value, 12.0);
    return v.status;
  };
  EXPECT_EQ(status_for(100), CheckStatus::Pass);
  EXPECT_EQ(status_for(12.5), CheckStatus::Warn);  // 12 > 90 % of 12.5
  EXPECT_EQ(status_for(11), CheckStatus::Fail);
  // The same cube, exactly, against its dense tessellation: no silhouette
  // error, both budgets pass.
  s.budgets = {};
  s.budgets.max_wrong_surface = 0.01;
  s.budgets.max_contour_chamfer_deg = 0.05;
  const SceneVerdict v = check_scene(s, {});
  ASSERT_EQ(budget_checks(v).size(), 2u);
  EXPECT_EQ(v.status, CheckStatus::Pass) << v;
  EXPECT_EQ(v.checks[0].code, "wrong_surface");
  EXPECT_LT(v.checks[0].value, 1e-3);
}

TEST(ArtDrop, AMissingFileFailsTheSceneWithItsReason) {
  testutil::ScratchDir dir;
  write_drop(dir);
  DropScene s{"cube", dir.path("dense.glb"), dir.path("nope.glb"), dir.path("layout.json"), {}};
  s.budgets.max_faces = 100;
  const SceneVerdict v = check_scene(s, {});
  EXPECT_EQ(v.status, CheckStatus::Fail);
  ASSERT_EQ(v.checks.size(), 1u);
  EXPECT_EQ(v.checks[0].code, "input");
  EXPECT_NE(v.checks[0].message.find("nope.glb"), std::string::npos) << v.checks[0].message;
  std::ostringstream printed;
  printed << v;
  EXPECT_EQ(printed.str().rfind("SceneVerdict[cube fail, 1 checks: input fail: 0 against 0 (", 0), 0u) << printed.str();
  EXPECT_NE(printed.str().find("nope.glb"), std::string::npos) << printed.str();
  // A layout without colour images cannot be scored: the scene fails, saying so.
  testutil::write_text(dir.path("bare.json"),
                       R"({"version": 1, "probes": [{"name": "p0", "position": [0.5, 0.5, 4]}]})");
  s.layout = dir.path("bare.json");
  s.simple = dir.path("simple.glb");
  s.budgets = {};
  s.budgets.min_ws_psnr_db = 20;
  const SceneVerdict w = check_scene(s, {});
  EXPECT_EQ(w.status, CheckStatus::Fail);
  EXPECT_NE(w.checks.back().message.find("colour image"), std::string::npos) << w.checks.back().message;
}

TEST(ArtDrop, ReaderWarningsAreAWarnCheckOfCodeInput) {
  testutil::ScratchDir dir;
  write_drop(dir);
  // A glTF whose scene name is a number: loaded, with a warning naming it.
  meshprep::write_mesh(testutil::make_cube(), dir.path("cube.gltf"));
  nlohmann::json g = nlohmann::json::parse(testutil::read_text(dir.path("cube.gltf")));
  g["scenes"][0]["name"] = 42;
  testutil::write_text(dir.path("cube.gltf"), g.dump());
  DropScene s{"named", dir.path("dense.glb"), dir.path("cube.gltf"), dir.path("layout.json"), {}};
  s.budgets.max_faces = 100;
  const SceneVerdict v = check_scene(s, {});
  EXPECT_EQ(v.status, CheckStatus::Warn) << v;
  const auto input =
      std::find_if(v.checks.begin(), v.checks.end(), [](const DropCheck& c) { return c.code == "input"; });
  ASSERT_NE(input, v.checks.end()) << v;
  EXPECT_EQ(input->status, CheckStatus::Warn);
  EXPECT_EQ(input->value, 1.0);
  EXPECT_NE(input->message.find("cube.gltf: ignored field of the wrong JSON type: scenes[0].name must be a string"),
            std::string::npos)
      << input->message;
  EXPECT_EQ(v.checks.front().code, "faces");  // the budgets first, then what every scene gets
}
