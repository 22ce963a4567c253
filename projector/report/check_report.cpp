#include "projector/report/check_report.h"

#include <filesystem>
#include <set>
#include <sstream>

#include "meshprep/util/file.h"
#include "projector/report/html_report.h"
#include "projector/report/json_number.h"
#include "projector/scene/json_input.h"

namespace projector {

namespace {
std::string shard_text(const CheckShard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }
}  // namespace

nlohmann::json check_report_json(const CheckRun& run) {
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : run.scenes) {
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : s.checks)
      checks.push_back({{"code", c.code},
                        {"status", to_string(c.status)},
                        {"value", json_number(c.value)},
                        {"limit", json_number(c.limit)},
                        {"message", c.message}});
    js.push_back({{"name", s.name}, {"status", to_string(s.status)}, {"checks", checks}, {"seconds", s.seconds}});
  }
  return {{"manifest", run.manifest},
          {"shard", shard_text(run.shard)},
          {"status", run.failed ? "fail" : "pass"},
          {"scenes", js}};
}

std::string check_report_html(const CheckRun& run) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>panoprep check</title><style>"
       "body{font-family:sans-serif}td,th{padding:2px 8px;text-align:left}"
       ".pass{background:#cfc}.warn{background:#ffc}.fail{background:#fcc}</style></head><body>\n"
    << "<h1>Art-drop check</h1><p>" << html_escape(run.manifest) << "</p>\n"
    << "<table><tr><th>scene</th><th>check</th><th>status</th><th>value</th><th>limit</th><th>message</th></tr>\n";
  for (const auto& s : run.scenes)
    for (std::size_t i = 0; i < s.checks.size(); ++i) {
      const auto& c = s.checks[i];
      h << "<tr class=\"" << to_string(c.status) << "\"><td>" << (i == 0 ? html_escape(s.name) : "") << "</td><td>"
        << c.code << "</td><td>" << to_string(c.status) << "</td><td>" << c.value << "</td><td>" << c.limit
        << "</td><td>" << html_escape(c.message) << "</td></tr>\n";
    }
  h << "</table></body></html>\n";
  return h.str();
}

std::string check_report_junit(const CheckRun& run) {
  std::ostringstream x;
  std::size_t tests = 0, failures = 0;
  for (const auto& s : run.scenes)
    for (const auto& c : s.checks) ++tests, failures += c.status == CheckStatus::Fail;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"panoprep check\" tests=\"" << tests
    << "\" failures=\"" << failures << "\">\n";
  for (const auto& s : run.scenes) {
    std::size_t f = 0;
    for (const auto& c : s.checks) f += c.status == CheckStatus::Fail;
    x << "  <testsuite name=\"" << html_escape(s.name) << "\" tests=\"" << s.checks.size() << "\" failures=\"" << f
      << "\" time=\"" << s.seconds << "\">\n";
    for (const auto& c : s.checks) {
      x << "    <testcase classname=\"" << html_escape(s.name) << "\" name=\"" << c.code << "\"";
      if (c.status == CheckStatus::Fail)
        x << ">\n      <failure message=\"" << html_escape(c.message) << "\">value " << c.value << ", limit " << c.limit
          << "</failure>\n    </testcase>\n";
      else
        x << "/>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

void write_check_reports(const CheckRun& run, const std::string& dir, const std::string& junit) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  meshprep::write_file_atomic((d / "report.json").string(), check_report_json(run).dump(2) + "\n");
  meshprep::write_file_atomic((d / "report.html").string(), check_report_html(run));
  if (!junit.empty()) meshprep::write_file_atomic(junit, check_report_junit(run));
}

MergedReports merge_check_reports(const std::vector<std::string>& paths) {
  nlohmann::json scenes = nlohmann::json::array();
  std::set<std::string> names;
  std::string manifest;
  bool failed = false;
  for (const std::string& path : paths) {
    const nlohmann::json r = read_json_file(path);
    const JsonInput in(path);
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
      CheckStatus status;
      if (!meshprep::enum_parse(kCheckStatusNames, in.string(sc["status"], where + ".status"), status))
        in.fail(where + ".status", "must be pass, warn or fail");
      if (!names.insert(name).second) in.fail(where + ".name", "scene '" + name + "' is in two reports");
      failed |= status == CheckStatus::Fail;
      scenes.push_back(sc);
    }
  }
  MergedReports m;
  m.scenes = scenes.size();
  m.failed = failed;
  m.report = {{"manifest", manifest},
              {"shard", "merged from " + std::to_string(paths.size())},
              {"status", failed ? "fail" : "pass"},
              {"scenes", scenes}};
  return m;
}

}  // namespace projector
