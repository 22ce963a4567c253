// A check run over shards, its reports, and the merge of shards' reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "projector/image/image.h"
#include "projector/pipeline/check.h"
#include "projector/pipeline/evaluate.h"
#include "projector/report/check_report.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// A drop of `n` scenes, each a 12-face cube, budget max_faces 12 (pass)
/// except every third, whose budget is 10 (fail).
std::string write_drop(const testutil::ScratchDir& dir, int n) {
  meshprep::write_mesh(testutil::make_cube(), dir.path("cube.glb"));
  testutil::write_text(dir.path("layout.json"),
                       R"({"version": 1, "probes": [{"name": "p0", "position": [0.5, 0.5, 4], "color": "p0.exr"}]})");
  write_image(dir.path("p0.exr"), Image(64, 32, 3, 0.5f));
  nlohmann::json scenes = nlohmann::json::array();
  for (int i = 0; i < n; ++i)
    scenes.push_back({{"name", "s" + std::to_string(i)},
                      {"dense", "cube.glb"},
                      {"simple", "cube.glb"},
                      {"layout", "layout.json"},
                      {"budgets", {{"max_faces", i % 3 == 2 ? 10 : 100}}}});
  testutil::write_text(dir.path("drop.json"), nlohmann::json{{"version", 1}, {"scenes", scenes}}.dump());
  return dir.path("drop.json");
}

}  // namespace

TEST(CheckRun, ShardsPartitionTheScenesAndMergeToTheWhole) {
  testutil::ScratchDir dir;
  const Manifest m = read_manifest(write_drop(dir, 5));
  const CheckRun whole = run_check(m, {});
  ASSERT_EQ(whole.scenes.size(), 5u);
  EXPECT_TRUE(whole.failed);
  EXPECT_EQ(whole.scenes[2].status, CheckStatus::Fail);
  EXPECT_EQ(whole.scenes[0].status, CheckStatus::Pass);
  std::vector<std::string> names;
  const CheckRun one = run_check(m, parse_shard("1/2"), {}, [&](const SceneVerdict& v) { names.push_back(v.name); });
  const CheckRun two = run_check(m, parse_shard("2/2"));
  EXPECT_EQ(names, (std::vector<std::string>{"s0", "s2", "s4"}));
  ASSERT_EQ(two.scenes.size(), 2u);
  EXPECT_EQ(two.scenes[0].name, "s1");
  EXPECT_FALSE(two.failed);
  write_check_reports(one, dir.path("r1"));
  write_check_reports(two, dir.path("r2"));
  const MergedReports merged = merge_check_reports({dir.path("r1/report.json"), dir.path("r2/report.json")});
  EXPECT_EQ(merged.scenes, 5u);
  EXPECT_TRUE(merged.failed);
  EXPECT_EQ(merged.report["shard"], "merged from 2");
  const nlohmann::json j = check_report_json(whole);
  std::set<std::string> a, b;
  for (const auto& s : j["scenes"]) a.insert(s["name"].get<std::string>() + s["status"].get<std::string>());
  for (const auto& s : merged.report["scenes"]) b.insert(s["name"].get<std::string>() + s["status"].get<std::string>());
  EXPECT_EQ(a, b);
  // A scene in two reports, or a status that is none: the file and field named.
  testutil::expect_input_error(
      [&] {
        merge_check_reports({dir.path("r1/report.json"), dir.path("r1/report.json")});
      },
      dir.path("r1/report.json"), "is in two reports");
  nlohmann::json bad = check_report_json(two);
  bad["scenes"][0]["status"] = "great";
  testutil::write_text(dir.path("bad.json"), bad.dump());
  testutil::expect_input_error([&] { merge_check_reports({dir.path("bad.json")}); }, dir.path("bad.json"),
                               "must be pass, warn or fail");
}

TEST(CheckRun, ShardTextIsIOverNWithinRange) {
  EXPECT_EQ(parse_shard("3/4").index, 3u);
  EXPECT_EQ(parse_shard("3/4").count, 4u);
  for (const char* bad : {"0/2", "3/2", "1/0", "1/2x", "a/b", "", "1"})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

TEST(CheckRun, JUnitCountsEveryCheckAndEachFailure) {
  testutil::ScratchDir dir;
  const CheckRun run = run_check(read_manifest(write_drop(dir, 3)), {});
  const std::string x = check_report_junit(run);
  // Four checks a scene: faces, probe_image, probe_placement, coverage.
  EXPECT_NE(x.find("<testsuites name=\"panoprep check\" tests=\"12\" failures=\"1\">"), std::string::npos) << x;
  EXPECT_NE(x.find("<failure message=\"faces is above the budget: decimate further (panoprep decimate --faces at "
                   "the limit)\">value 12, limit 10</failure>"),
            std::string::npos)
      << x;
  write_check_reports(run, dir.path("r"));
  const std::string h = testutil::read_text(dir.path("r/report.html"));
  EXPECT_NE(h.find("<tr class=\"fail\"><td><a href=\"#scene-s2\">s2</a></td><td>faces</td>"), std::string::npos) << h;
  EXPECT_NE(h.find("3 scenes: 1 fail, 0 warn, 2 pass. Checks: 1 fail, 0 warn, 11 pass."), std::string::npos) << h;
  // Each scene's pictures: written, listed in report.json, embedded in the page.
  const nlohmann::json j = nlohmann::json::parse(testutil::read_text(dir.path("r/report.json")));
  EXPECT_EQ(j["counts"], (nlohmann::json{{"fail", 1}, {"warn", 0}, {"pass", 11}}));
  ASSERT_GE(j["scenes"][0]["pictures"].size(), 2u);
  for (const auto& p : j["scenes"][0]["pictures"])
    EXPECT_TRUE(std::filesystem::exists(dir.path("r/" + p["file"].get<std::string>()))) << p;
  EXPECT_NE(h.find("<img alt=\"silhouette against the dense mesh"), std::string::npos);
  EXPECT_NE(h.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_NE(h.find("<figure class=\"plot\" data-code=\"faces\">"), std::string::npos);
}

TEST(Evaluate, TheSilhouetteNeedsADenseMeshAndScoresNeedImages) {
  testutil::ScratchDir dir;
  const meshprep::Mesh cube = testutil::make_cube();
  const Layout l = testutil::layout_of({{0.5, 0.5, 4}});
  EvaluateOptions o;
  o.score = false;
  o.silhouette_options.width = 64;
  const Evaluation none = evaluate(cube, nullptr, "layout.json", l, o);
  EXPECT_FALSE(none.silhouette.has_value());
  const Evaluation same = evaluate(cube, &cube, "layout.json", l, o);
  ASSERT_TRUE(same.silhouette.has_value());
  EXPECT_EQ(same.silhouette->mean.wrong_surface, 0.0);
  EXPECT_EQ(same.silhouette->mean.coverage_error, 0.0);
  o.score = true;  // no probe has a colour image
  testutil::expect_input_error([&] { evaluate(cube, &cube, "layout.json", l, o); }, "layout.json",
                               "no probe has a colour image");
  std::ostringstream s;
  s << same;
  EXPECT_EQ(s.str().rfind("Evaluation[silhouette ", 0), 0u) << s.str();
}

TEST(CheckRun, AContourFBudgetIsJudgedFromTheSilhouette) {
  testutil::ScratchDir dir;
  meshprep::write_mesh(testutil::make_sphere(48, 24, 1.0), dir.path("dense.glb"));
  meshprep::write_mesh(testutil::make_sphere(6, 3, 1.0), dir.path("simple.glb"));
  testutil::write_text(dir.path("layout.json"), R"({"version": 1, "probes": [{"name": "p0", "position": [0, 0, 4]}]})");
  testutil::write_text(dir.path("drop.json"), R"({"version": 1, "scenes": [
    {"name": "same", "dense": "dense.glb", "simple": "dense.glb", "layout": "layout.json",
     "budgets": {"min_contour_f": 0.9}},
    {"name": "coarse", "dense": "dense.glb", "simple": "simple.glb", "layout": "layout.json",
     "budgets": {"min_contour_f": 0.9}}]})");
  const CheckRun run = run_check(read_manifest(dir.path("drop.json")), {});
  ASSERT_EQ(run.scenes.size(), 2u);
  // The budget's check comes first (then the checks every scene gets).
  ASSERT_EQ(run.scenes[0].checks.size(), 4u);
  EXPECT_EQ(run.scenes[0].checks[0].code, "contour_f");
  EXPECT_EQ(run.scenes[0].checks[0].value, 1.0);
  EXPECT_EQ(run.scenes[0].checks[0].status, CheckStatus::Pass);
  EXPECT_EQ(run.scenes[1].checks[0].status, CheckStatus::Fail) << run.scenes[1];
  EXPECT_EQ(run.scenes[1].status, CheckStatus::Fail) << run.scenes[1];
  EXPECT_LT(run.scenes[1].checks[0].value, 0.9);
}

TEST(CheckRun, ScenesAtOnceFollowTheCoresTheScenesAndTheMemory) {
  testutil::ScratchDir dir;
  const Manifest m = read_manifest(write_drop(dir, 6));
  DropCheckOptions o;
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(scene_concurrency(m.scenes, o, 1e9), std::min(cores, 6));
  o.parallel_scenes = 4;
  EXPECT_EQ(scene_concurrency(m.scenes, o, 1e9), 4);
  EXPECT_EQ(scene_concurrency({m.scenes[0], m.scenes[1]}, o, 1e9), 2);  // never more than the scenes
  // A scene's estimate is its files' bytes x 20 + 64 MB: twice it in half
  // the memory fits one scene at a time, not more.
  const double each = scene_memory_mb(m.scenes[0]);
  EXPECT_GT(each, 64.0);
  EXPECT_LT(each, 65.0);
  EXPECT_EQ(scene_concurrency(m.scenes, o, 2 * each), 1);
  EXPECT_EQ(scene_concurrency(m.scenes, o, 6 * each), 3);
  EXPECT_EQ(scene_concurrency(m.scenes, o, 1.0), 1);  // at least one
}

TEST(CheckRun, ScenesInParallelGiveTheVerdictsOfOneAtATimeInManifestOrder) {
  testutil::ScratchDir dir;
  const Manifest m = read_manifest(write_drop(dir, 5));
  DropCheckOptions one, many;
  one.parallel_scenes = 1;
  many.parallel_scenes = 3;
  std::vector<std::string> order;
  const CheckRun a = run_check(m, {}, one);
  const CheckRun b = run_check(m, {}, many, [&](const SceneVerdict& v) { order.push_back(v.name); });
  EXPECT_EQ(order, (std::vector<std::string>{"s0", "s1", "s2", "s3", "s4"}));
  ASSERT_EQ(a.scenes.size(), b.scenes.size());
  for (std::size_t i = 0; i < a.scenes.size(); ++i) {
    EXPECT_EQ(a.scenes[i].name, b.scenes[i].name);
    ASSERT_EQ(a.scenes[i].checks.size(), b.scenes[i].checks.size());
    for (std::size_t k = 0; k < a.scenes[i].checks.size(); ++k) {
      EXPECT_EQ(a.scenes[i].checks[k].code, b.scenes[i].checks[k].code);
      EXPECT_EQ(a.scenes[i].checks[k].value, b.scenes[i].checks[k].value) << a.scenes[i].checks[k].code;
    }
  }
  EXPECT_EQ(a.failed, b.failed);
}
