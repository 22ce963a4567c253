// panoprep advise MESH --layout L.json [--dense D] --report R.json: settings
// derived per scene and per probe (projector/pipeline/advise.h).
#include <cstdio>
#include <optional>

#include "cli/command.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "projector/pipeline/advise.h"
#include "projector/scene/layout.h"

namespace panoprep::cli {

Command add_advise_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, dense, report;
    projector::AdviseOptions advise;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("advise", "Settings derived per scene and probe: depth maps, probes, faces");
  sub->add_option("MESH", o->mesh, "The mesh to project (usually the simplified one)")->required();
  sub->add_option("--layout", o->layout, "Probe layout")->required();
  sub->add_option("--dense", o->dense, "The dense mesh: features, coverage and faces are judged on it");
  sub->add_option("--report", o->report, "JSON report")->required();
  add_verbosity_flags(sub);
  return {sub, [o]() {
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh);
            std::optional<meshprep::Mesh> dense;
            if (!o->dense.empty()) dense = meshprep::read_mesh(o->dense);
            const projector::Advice a = projector::advise(mesh, dense ? &*dense : nullptr, layout, o->advise);
            meshprep::write_file_atomic(o->report, projector::advice_json(a).dump(2) + "\n");
            for (const projector::ProbeAdvice& p : a.probes)
              std::printf("%s: depth %d %s (thinnest: %.3g m at %.3g m), sees alone %.2f %%\n", p.name.c_str(),
                          p.depth_res, projector::to_string(p.depth_encoding), p.smallest_feature_m,
                          p.feature_distance_m, 100 * p.unique_coverage);
            for (const std::string& r : a.redundant_probes) std::printf("redundant: %s\n", r.c_str());
            for (const projector::SuggestedProbe& s : a.suggested_probes)
              std::printf("suggested: a probe at (%.2f, %.2f, %.2f) adds %.2f %%\n", s.position.x, s.position.y,
                          s.position.z, 100 * s.coverage_gain);
            for (const auto& f : a.faces_for_error) std::printf("faces for %.3g deg: %zu\n", f.max_error_deg, f.faces);
            if (a.image.width > 0) {
              std::printf("probe images: %d of %d px suffice leave one out%s (", a.image.sufficient_width,
                          a.image.width, a.image.still_improving ? ", and wider ones may still gain" : "");
              for (std::size_t i = 0; i < a.image.steps.size(); ++i)
                std::printf("%s%d px %.2f dB", i ? ", " : "", a.image.steps[i].width, a.image.steps[i].ws_psnr_db);
              std::printf(")\n");
            }
            return kOk;
          }};
}

}  // namespace panoprep::cli
