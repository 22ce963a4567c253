// panoprep check MANIFEST [--report-dir D] [--junit F] [--shard I/N]: batch
// check of an art drop; report.json, report.html and JUnit XML.
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/json_number.h"
#include "meshprep/util/file.h"
#include "meshprep/util/progress.h"
#include "projector/pipeline/check.h"
#include "projector/scene/json_input.h"
#include "samples/html_report.h"

namespace panoprep::cli {

namespace {

nlohmann::json report_json(const std::string& manifest, const std::string& shard,
                           const std::vector<projector::SceneVerdict>& scenes, bool failed) {
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : scenes) {
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : s.checks)
      checks.push_back({{"code", c.code},
                        {"status", c.status},
                        {"value", json_number(c.value)},
                        {"limit", json_number(c.limit)},
                        {"message", c.message}});
    js.push_back({{"name", s.name}, {"status", s.status}, {"checks", checks}, {"seconds", s.seconds}});
  }
  return {{"manifest", manifest}, {"shard", shard}, {"status", failed ? "fail" : "pass"}, {"scenes", js}};
}

std::string report_html(const std::string& manifest, const std::vector<projector::SceneVerdict>& scenes) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>panoprep check</title><style>"
       "body{font-family:sans-serif}td,th{padding:2px 8px;text-align:left}"
       ".pass{background:#cfc}.warn{background:#ffc}.fail{background:#fcc}</style></head><body>\n"
    << "<h1>Art-drop check</h1><p>" << samples::html_escape(manifest) << "</p>\n"
    << "<table><tr><th>scene</th><th>check</th><th>status</th><th>value</th><th>limit</th><th>message</th></tr>\n";
  for (const auto& s : scenes)
    for (std::size_t i = 0; i < s.checks.size(); ++i) {
      const auto& c = s.checks[i];
      h << "<tr class=\"" << c.status << "\"><td>" << (i == 0 ? samples::html_escape(s.name) : "") << "</td><td>"
        << c.code << "</td><td>" << c.status << "</td><td>" << c.value << "</td><td>" << c.limit << "</td><td>"
        << samples::html_escape(c.message) << "</td></tr>\n";
    }
  h << "</table></body></html>\n";
  return h.str();
}

/// A test case per check, in a suite per scene: CI shows each failed budget.
std::string report_junit(const std::vector<projector::SceneVerdict>& scenes) {
  std::ostringstream x;
  std::size_t tests = 0, failures = 0;
  for (const auto& s : scenes)
    for (const auto& c : s.checks) ++tests, failures += c.status == "fail";
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"panoprep check\" tests=\"" << tests
    << "\" failures=\"" << failures << "\">\n";
  for (const auto& s : scenes) {
    std::size_t f = 0;
    for (const auto& c : s.checks) f += c.status == "fail";
    x << "  <testsuite name=\"" << samples::html_escape(s.name) << "\" tests=\"" << s.checks.size() << "\" failures=\""
      << f << "\" time=\"" << s.seconds << "\">\n";
    for (const auto& c : s.checks) {
      x << "    <testcase classname=\"" << samples::html_escape(s.name) << "\" name=\"" << c.code << "\"";
      if (c.status == "fail")
        x << ">\n      <failure message=\"" << samples::html_escape(c.message) << "\">value " << c.value << ", limit "
          << c.limit << "</failure>\n    </testcase>\n";
      else
        x << "/>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

}  // namespace

Command add_check_command(CLI::App& app) {
  struct Opts {
    std::string manifest, report_dir = ".", junit, shard;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("check", "Batch check of an art drop against its budgets");
  sub->add_option("MANIFEST", o->manifest, "The drop's manifest (JSON)")->required();
  sub->add_option("--report-dir", o->report_dir, "Folder for report.json and report.html")->capture_default_str();
  sub->add_option("--junit", o->junit, "Also a JUnit XML file");
  sub->add_option("--shard", o->shard, "I/N: check only scenes I, I + N, ... (1-based)");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            std::size_t index = 1, count = 1;
            if (!o->shard.empty()) {
              char rest = 0;
              if (std::sscanf(o->shard.c_str(), "%zu/%zu%c", &index, &count, &rest) != 2 || count == 0 || index == 0 ||
                  index > count)
                throw UsageError("--shard must be I/N with 1 <= I <= N, not '" + o->shard + "'");
            }
            const projector::Manifest m = projector::read_manifest(o->manifest);
            std::vector<projector::SceneVerdict> verdicts;
            bool failed = false;
            // The scenes of this shard: each one's renders and scores report through this.
            const std::size_t mine = m.scenes.size() >= index ? (m.scenes.size() - index) / count + 1 : 0;
            meshprep::Progress progress("check", mine);
            for (std::size_t i = index - 1; i < m.scenes.size(); i += count) {
              verdicts.push_back(projector::check_scene(m.scenes[i], {}));
              progress.advance();
              const auto& v = verdicts.back();
              failed |= v.status == "fail";
              std::printf("%s: %s", v.name.c_str(), v.status.c_str());
              for (const auto& c : v.checks)
                if (c.status != "pass") std::printf("; %s %s: %s", c.code.c_str(), c.status.c_str(), c.message.c_str());
              std::printf("\n");
            }
            const std::string shard = std::to_string(index) + "/" + std::to_string(count);
            std::filesystem::create_directories(o->report_dir);
            const std::filesystem::path dir(o->report_dir);
            meshprep::write_file_atomic((dir / "report.json").string(),
                                        report_json(o->manifest, shard, verdicts, failed).dump(2) + "\n");
            meshprep::write_file_atomic((dir / "report.html").string(), report_html(o->manifest, verdicts));
            if (!o->junit.empty()) meshprep::write_file_atomic(o->junit, report_junit(verdicts));
            return failed ? kCheckFailed : kOk;
          }};
}

Command add_merge_command(CLI::App& app) {
  struct Opts {
    std::vector<std::string> reports;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("merge", "Merges the shard reports of panoprep check into one");
  sub->add_option("REPORTS", o->reports, "report.json of each shard")->required();
  sub->add_option("-o,--out", o->out, "The merged report.json")->required();
  add_verbosity_flags(sub);
  return {sub, [o]() {
            nlohmann::json scenes = nlohmann::json::array();
            std::set<std::string> names;
            std::string manifest;
            bool failed = false;
            for (const std::string& path : o->reports) {
              const nlohmann::json r = projector::read_json_file(path);
              const projector::JsonInput in(path);
              in.only_keys(r, "report", {"manifest", "shard", "status", "scenes"});
              if (!r.contains("scenes") || !r["scenes"].is_array()) in.fail("scenes", "missing or not an array");
              if (r.contains("manifest")) {
                const std::string m = in.string(r["manifest"], "manifest");
                if (manifest.empty()) manifest = m;
                if (m != manifest) in.fail("manifest", "'" + m + "', not the first report's '" + manifest + "'");
              }
              for (std::size_t i = 0; i < r["scenes"].size(); ++i) {
                const nlohmann::json& sc = r["scenes"][i];
                const std::string where = "scenes[" + std::to_string(i) + "]";
                in.only_keys(sc, where, {"name", "status", "checks", "seconds"});
                if (!sc.contains("name") || !sc.contains("status")) in.fail(where, "needs a name and a status");
                const std::string name = in.string(sc["name"], where + ".name");
                const std::string status = in.string(sc["status"], where + ".status");
                if (status != "pass" && status != "warn" && status != "fail")
                  in.fail(where + ".status", "must be pass, warn or fail");
                if (!names.insert(name).second) in.fail(where + ".name", "scene '" + name + "' is in two reports");
                failed |= status == "fail";
                scenes.push_back(sc);
              }
            }
            const nlohmann::json merged = {{"manifest", manifest},
                                           {"shard", "merged from " + std::to_string(o->reports.size())},
                                           {"status", failed ? "fail" : "pass"},
                                           {"scenes", scenes}};
            meshprep::write_file_atomic(o->out, merged.dump(2) + "\n");
            std::printf("%zu scenes from %zu reports: %s\n", scenes.size(), o->reports.size(),
                        failed ? "fail" : "pass");
            return failed ? kCheckFailed : kOk;
          }};
}

}  // namespace panoprep::cli
