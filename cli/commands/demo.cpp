// panoprep demo [OUT_DIR]
#include <cstdio>

#include "cli/command.h"
#include "samples/demo.h"

namespace panoprep::cli {

Command add_demo_command(CLI::App& app) {
  auto o = std::make_shared<samples::DemoOptions>();
  CLI::App* sub = app.add_subcommand("demo", "The whole pipeline on the bundled sample scene, with an HTML report");
  sub->add_option("OUT_DIR", o->out_dir, "Where the sample, images and report.html go")->capture_default_str();
  sub->add_option("--detail", o->detail, "Sample tessellation (1: ~1.3M triangles)")
      ->capture_default_str()
      ->check(CLI::Range(0.005, 4.0));
  sub->add_option("--preview-width", o->preview_width, "Width of the 360 previews")
      ->capture_default_str()
      ->check(CLI::Range(16, 16384));
  sub->add_flag("--regenerate", o->force_regenerate, "Rebuild the sample even if a cached copy exists");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            const samples::DemoResult r = samples::run_demo(*o);
            std::printf("report: %s (%.1f s)\ncheck of the sample's drop: %s\npreview: %s\n", r.report_html.c_str(),
                        r.seconds, r.check_html.c_str(), r.preview_html.c_str());
            return kOk;
          }};
}

}  // namespace panoprep::cli
