// panoprep check MANIFEST [--report-dir D] [--junit F] [--shard I/N] [--jobs N]: batch
// check of an art drop; report.json, report.html and JUnit XML.
#include <cstdio>
#include <stdexcept>

#include "cli/command.h"
#include "meshprep/util/file.h"
#include "projector/pipeline/check.h"
#include "projector/report/check_report.h"

namespace panoprep::cli {

Command add_check_command(CLI::App& app) {
  struct Opts {
    std::string manifest, report_dir = ".", junit, shard;
    projector::DropCheckOptions check;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("check", "Batch check of an art drop against its budgets");
  sub->add_option("MANIFEST", o->manifest, "The drop's manifest (JSON)")->required();
  sub->add_option("--report-dir", o->report_dir, "Folder for report.json and report.html")->capture_default_str();
  sub->add_option("--junit", o->junit, "Also a JUnit XML file");
  sub->add_option("--shard", o->shard, "I/N: check only scenes I, I + N, ... (1-based)");
  sub->add_option("--jobs", o->check.parallel_scenes,
                  "Scenes checked at once (0: as many as the cores and half the available memory allow)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_verbosity_flags(sub);
  return {sub, [o]() {
            projector::CheckShard shard;
            if (!o->shard.empty()) try {
                shard = projector::parse_shard(o->shard);
              } catch (const std::invalid_argument& e) {
                throw UsageError(e.what());
              }
            const projector::Manifest m = projector::read_manifest(o->manifest);
            const projector::CheckRun run =
                projector::run_check(m, shard, o->check, [](const projector::SceneVerdict& v) {
                  std::printf("%s: %s", v.name.c_str(), projector::to_string(v.status));
                  for (const auto& c : v.checks)
                    if (c.status != projector::CheckStatus::Pass)
                      std::printf("; %s %s: %s", c.code.c_str(), projector::to_string(c.status), c.message.c_str());
                  std::printf("\n");
                });
            projector::write_check_reports(run, o->report_dir, o->junit);
            return run.failed ? kCheckFailed : kOk;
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
            const projector::MergedReports merged = projector::merge_check_reports(o->reports);
            meshprep::write_file_atomic(o->out, merged.report.dump(2) + "\n");
            std::printf("%zu scenes from %zu reports: %s\n", merged.scenes, o->reports.size(),
                        merged.failed ? "fail" : "pass");
            return merged.failed ? kCheckFailed : kOk;
          }};
}

}  // namespace panoprep::cli
