// The reports of `panoprep check` and `panoprep merge` (CONTRACT.md):
// report.json, report.html and JUnit XML of the scenes' verdicts, and the
// merge of shards' report.json files into one.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "projector/pipeline/check.h"

namespace projector {

/// {"manifest", "shard", "status", "counts", "scenes": [{"name", "status",
/// "counts", "checks": [...], "pictures": [{"name", "caption", "file"}],
/// "seconds"}]}; counts: {"fail", "warn", "pass"} checks.
nlohmann::json check_report_json(const CheckRun& run);
/// A page that works offline as one file: the counts by severity, a row a
/// scene and check, a plot a measured check across scenes (value against
/// limit), and each scene's pictures, read from `dir`/images (written by
/// write_check_reports) and embedded.
std::string check_report_html(const CheckRun& run, const std::string& dir);
/// A test suite a scene, a test case a check: CI shows each failed budget.
std::string check_report_junit(const CheckRun& run);

/// Writes `dir`/images/<scene>_<picture>.png, `dir`/report.json and
/// `dir`/report.html (and `junit` when not empty), each atomically;
/// creates `dir`.
void write_check_reports(const CheckRun& run, const std::string& dir, const std::string& junit = "");

/// The shards' reports as one, in the order given. Throws
/// meshprep::InputError (naming the file and the field) for a report that
/// is not one, names another manifest, or repeats a scene.
struct MergedReports {
  nlohmann::json report;  ///< as check_report_json, shard "merged from N"
  std::size_t scenes = 0;
  bool failed = false;
};
MergedReports merge_check_reports(const std::vector<std::string>& paths);

}  // namespace projector
