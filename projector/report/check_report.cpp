#include "projector/report/check_report.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "meshprep/util/file.h"
#include "projector/image/image.h"
#include "projector/report/html_report.h"
#include "projector/report/json_number.h"
#include "projector/scene/json_input.h"

namespace projector {

namespace {
std::string shard_text(const CheckShard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

/// A scene's name as a file stem: letters, digits, '-' and '_' kept, the
/// rest '_'.
std::string file_stem(const std::string& name) {
  std::string o = name;
  for (char& c : o)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return o;
}

/// {"fail", "warn", "pass"}: how many checks have each status.
nlohmann::json status_counts(const std::vector<const DropCheck*>& checks) {
  std::size_t n[3] = {0, 0, 0};
  for (const DropCheck* c : checks) ++n[static_cast<int>(c->status)];
  return {{"fail", n[2]}, {"warn", n[1]}, {"pass", n[0]}};
}

std::vector<const DropCheck*> all_checks(const CheckRun& run) {
  std::vector<const DropCheck*> out;
  for (const auto& s : run.scenes)
    for (const auto& c : s.checks) out.push_back(&c);
  return out;
}

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// Codes whose value is a minimum (higher is better).
bool is_minimum(const std::string& code) { return code == "ws_psnr_db" || code == "contour_f"; }

/// One SVG a measured check: a bar a scene, its value over its limit (the
/// scenes' limits may differ), a line at 1 (the limit), bars coloured by
/// status and labelled "value / limit".
std::string budget_plot(const std::string& code, const CheckRun& run) {
  struct Bar {
    std::string scene;
    const DropCheck* c;
    double ratio;
  };
  std::vector<Bar> bars;
  double top = 1;
  for (const auto& s : run.scenes)
    for (const auto& c : s.checks)
      if (c.code == code) {
        const double r = c.limit > 0 ? c.value / c.limit : (c.value > 0 ? 2.0 : 0.0);
        bars.push_back({s.name, &c, r});
        top = std::max(top, r);
      }
  if (bars.empty()) return "";
  const int label = 170, plot = 360, row = 20, h = int(bars.size()) * row + 24;
  const double scale = plot / (top * 1.05);
  std::ostringstream o;
  o << "<figure class=\"plot\" data-code=\"" << code << "\"><svg xmlns=\"http://www.w3.org/2000/svg\" width=\""
    << label + plot + 130 << "\" height=\"" << h << "\" role=\"img\">";
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const DropCheck& c = *bars[i].c;
    const int y = int(i) * row + 4;
    const double w = std::max(1.0, bars[i].ratio * scale);
    o << "<text x=\"" << label - 6 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\">" << html_escape(bars[i].scene)
      << "</text><rect class=\"" << to_string(c.status) << "\" x=\"" << label << "\" y=\"" << y << "\" width=\"" << w
      << "\" height=\"" << row - 6 << "\"/><text x=\"" << label + w + 4 << "\" y=\"" << y + 13 << "\">"
      << number_text(c.value) << " / " << number_text(c.limit) << "</text>";
  }
  const double lx = label + scale;
  o << "<line x1=\"" << lx << "\" x2=\"" << lx << "\" y1=\"0\" y2=\"" << h - 18
    << "\" stroke=\"#000\" stroke-dasharray=\"4 3\"/><text x=\"" << lx << "\" y=\"" << h - 4
    << "\" text-anchor=\"middle\">the limit</text></svg><figcaption>" << code << ", value over limit"
    << (is_minimum(code) ? " (a minimum: at or beyond the line passes)" : " (a maximum: within the line passes)")
    << "</figcaption></figure>\n";
  return o.str();
}

/// The scene's advice as tables (nothing when there is none).
std::string advice_html(const nlohmann::json& a) {
  if (!a.is_object()) return "";
  std::ostringstream h;
  h << "<h4>Advice</h4><table class=\"advice\"><tr><th>probe</th><th>depth map</th><th>thinnest seen</th>"
       "<th>sees alone</th></tr>";
  for (const auto& p : a["probes"])
    h << "<tr><td>" << html_escape(p["name"].get<std::string>()) << "</td><td>" << p["depth_res"].get<int>() << " "
      << p["depth_encoding"].get<std::string>() << "</td><td>" << number_text(p["smallest_feature_m"].get<double>())
      << " m at " << number_text(p["feature_distance_m"].get<double>()) << " m</td><td>"
      << number_text(100 * p["unique_coverage"].get<double>()) << " %</td></tr>";
  h << "</table><p>";
  if (!a["redundant_probes"].empty()) {
    h << "Probes that add nothing to what the others see:";
    for (const auto& r : a["redundant_probes"]) h << " " << html_escape(r.get<std::string>());
    h << ". ";
  }
  for (const auto& s : a["suggested_probes"])
    h << "A probe at (" << number_text(s["position"][0].get<double>()) << ", "
      << number_text(s["position"][1].get<double>()) << ", " << number_text(s["position"][2].get<double>())
      << ") would add " << number_text(100 * s["coverage_gain"].get<double>()) << " % of the surface. ";
  for (const auto& f : a["faces_for_error"])
    h << "Faces for " << number_text(f["max_error_deg"].get<double>()) << " deg: " << f["faces"].get<std::size_t>()
      << ". ";
  if (a.contains("image") && a["image"]["width"].get<int>() > 0) {
    const auto& im = a["image"];
    h << "Probe images: " << im["sufficient_width"].get<int>() << " px of " << im["width"].get<int>()
      << " score as well leave one out";
    if (im["still_improving"].get<bool>()) h << ", and the full width still gains: wider images would help";
    h << " (";
    bool first = true;
    for (const auto& st : im["steps"]) {
      h << (first ? "" : ", ") << st["width"].get<int>()
        << " px: " << (st["ws_psnr_db"].is_number() ? number_text(st["ws_psnr_db"].get<double>()) : std::string("-"))
        << " dB";
      first = false;
    }
    h << "). ";
  }
  h << "</p>";
  return h.str();
}

/// The picture's file, relative to the report's folder.
std::string picture_file(const SceneVerdict& s, const CheckPicture& p) {
  return "images/" + file_stem(s.name) + "_" + p.name + ".png";
}

}  // namespace

nlohmann::json check_report_json(const CheckRun& run) {
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : run.scenes) {
    nlohmann::json checks = nlohmann::json::array(), pictures = nlohmann::json::array();
    std::vector<const DropCheck*> own;
    for (const auto& c : s.checks) {
      own.push_back(&c);
      checks.push_back({{"code", c.code},
                        {"status", to_string(c.status)},
                        {"value", json_number(c.value)},
                        {"limit", json_number(c.limit)},
                        {"message", c.message}});
    }
    for (const auto& p : s.pictures)
      pictures.push_back({{"name", p.name}, {"caption", p.caption}, {"file", picture_file(s, p)}});
    js.push_back({{"name", s.name},
                  {"status", to_string(s.status)},
                  {"counts", status_counts(own)},
                  {"checks", checks},
                  {"pictures", pictures},
                  {"advice", s.advice},
                  {"seconds", s.seconds}});
  }
  return {{"manifest", run.manifest},
          {"shard", shard_text(run.shard)},
          {"status", run.failed ? "fail" : "pass"},
          {"counts", status_counts(all_checks(run))},
          {"scenes", js}};
}

std::string check_report_html(const CheckRun& run, const std::string& dir) {
  std::size_t scenes[3] = {0, 0, 0};
  for (const auto& s : run.scenes) ++scenes[static_cast<int>(s.status)];
  const nlohmann::json counts = status_counts(all_checks(run));
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>panoprep check</title><style>"
       "body{font-family:sans-serif;max-width:1500px;margin:1em auto;color:#222}"
       "table{border-collapse:collapse}td,th{padding:2px 8px;text-align:left;border-bottom:1px solid #ddd}"
       ".pass{background:#cfc;fill:#6c6}.warn{background:#ffc;fill:#dc3}.fail{background:#fcc;fill:#d55}"
       ".figs{display:flex;flex-wrap:wrap;gap:10px}figure{margin:0}figcaption{font-size:85%;color:#555;max-width:"
       "512px}svg text{font-size:12px}section.scene{border-top:2px solid #888;margin-top:1.5em}</style></head><body>\n"
    << "<h1>Art-drop check</h1>\n<p>Manifest " << html_escape(run.manifest) << ", shard " << shard_text(run.shard)
    << ".</p>\n<p id=\"summary\" class=\"" << (run.failed ? "fail" : "pass") << "\">" << run.scenes.size()
    << " scenes: " << scenes[2] << " fail, " << scenes[1] << " warn, " << scenes[0]
    << " pass. Checks: " << counts["fail"] << " fail, " << counts["warn"] << " warn, " << counts["pass"]
    << " pass.</p>\n"
    << "<h2>Checks</h2>\n<table id=\"checks\"><tr><th>scene</th><th>check</th><th>status</th><th>value</th>"
       "<th>limit</th><th>what to do</th></tr>\n";
  for (const auto& s : run.scenes)
    for (std::size_t i = 0; i < s.checks.size(); ++i) {
      const auto& c = s.checks[i];
      h << "<tr class=\"" << to_string(c.status) << "\"><td>"
        << (i == 0 ? "<a href=\"#scene-" + file_stem(s.name) + "\">" + html_escape(s.name) + "</a>" : "") << "</td><td>"
        << c.code << "</td><td>" << to_string(c.status) << "</td><td>" << number_text(c.value) << "</td><td>"
        << number_text(c.limit) << "</td><td>" << html_escape(c.message) << "</td></tr>\n";
    }
  h << "</table>\n<h2>Budgets across scenes</h2>\n<div class=\"figs\">\n";
  std::vector<std::string> codes;
  for (const auto& s : run.scenes)
    for (const auto& c : s.checks)
      if (c.code != "input" && c.code != "probe_image" && c.code != "probe_placement" &&
          std::find(codes.begin(), codes.end(), c.code) == codes.end())
        codes.push_back(c.code);
  for (const std::string& code : codes) h << budget_plot(code, run);
  h << "</div>\n<h2>Scenes</h2>\n";
  for (const auto& s : run.scenes) {
    h << "<section class=\"scene\" id=\"scene-" << file_stem(s.name) << "\" data-scene=\"" << html_escape(s.name)
      << "\"><h3 class=\"" << to_string(s.status) << "\">" << html_escape(s.name) << ": " << to_string(s.status)
      << "</h3>\n";
    if (s.pictures.empty()) h << "<p>No pictures: the scene could not be read.</p>\n";
    h << "<div class=\"figs\">";
    for (const auto& p : s.pictures)
      h << "<figure><img alt=\"" << html_escape(p.caption) << "\" width=\"512\" src=\""
        << data_uri((std::filesystem::path(dir) / picture_file(s, p)).string(), "image/png") << "\"><figcaption>"
        << html_escape(p.caption) << "</figcaption></figure>";
    h << "</div>" << advice_html(s.advice) << "</section>\n";
  }
  h << "</body></html>\n";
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
  for (const auto& s : run.scenes)
    for (const auto& p : s.pictures) {
      std::filesystem::create_directories(d / "images");
      write_image((d / picture_file(s, p)).string(), p.image);
    }
  meshprep::write_file_atomic((d / "report.json").string(), check_report_json(run).dump(2) + "\n");
  meshprep::write_file_atomic((d / "report.html").string(), check_report_html(run, dir));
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
    in.only_keys(r, "report", {"manifest", "shard", "status", "counts", "scenes"});
    if (!r.contains("scenes") || !r["scenes"].is_array()) in.fail("scenes", "missing or not an array");
    if (r.contains("manifest")) {
      const std::string m = in.string(r["manifest"], "manifest");
      if (manifest.empty()) manifest = m;
      if (m != manifest) in.fail("manifest", "'" + m + "', not the first report's '" + manifest + "'");
    }
    for (std::size_t i = 0; i < r["scenes"].size(); ++i) {
      const nlohmann::json& sc = r["scenes"][i];
      const std::string where = "scenes[" + std::to_string(i) + "]";
      in.only_keys(sc, where, {"name", "status", "counts", "checks", "pictures", "advice", "seconds"});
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
