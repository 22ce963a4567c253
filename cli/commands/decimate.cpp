// panoprep clean IN -o OUT, panoprep decimate IN -o OUT (--faces N | --ratio R | --max-error-deg E)
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "meshprep/clean.h"
#include "meshprep/decimate.h"
#include "meshprep/decimate/manifold.h"
#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "meshprep/util/file.h"
#include "meshprep/util/log.h"
#include "projector/pipeline/prepare.h"
#include "projector/scene/layout.h"

namespace panoprep::cli {

namespace {

/// decimate notes --shells wrap when at least this many pieces went whole
/// without shells (edge collapse ran out on clutter).
constexpr std::size_t kPiecesRemovedHint = 10;

}  // namespace

Command add_clean_command(CLI::App& app) {
  struct Opts {
    std::string in, out, report;
    meshprep::CleanOptions c;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("clean", "Welds vertices, removes degenerate and duplicate faces");
  sub->add_option("IN", o->in, "Input mesh")->required();
  sub->add_option("-o,--output", o->out, "Output mesh")->required();
  sub->add_option("--weld-tolerance", o->c.weld_tolerance, "x the bounding-box diagonal")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.1));
  sub->add_option("--report", o->report, "JSON report");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            meshprep::Mesh m = meshprep::read_mesh(o->in);
            const meshprep::CleanReport r = meshprep::clean(m, o->c);
            if (m.face_count() == 0) throw meshprep::InputError(o->in, "no faces are left after cleaning");
            meshprep::write_mesh(m, o->out);
            // What is left for decimation to deal with: open borders, edges of
            // three or more faces, vertices where pieces only touch.
            const meshprep::TopologyCounts t = meshprep::count_topology(m.faces, m.vertex_count());
            const meshprep::ManifoldSplit nm = meshprep::count_non_manifold_vertices(m);
            if (!o->report.empty()) {
              nlohmann::json j = projector::clean_report_json(r);
              j["topology"] = {{"components", t.components},
                               {"border_edges", t.border_edges},
                               {"non_manifold_edges", t.non_manifold_edges},
                               {"non_manifold_vertices", nm.vertices_split}};
              meshprep::write_file_atomic(o->report, j.dump(2) + "\n");
            }
            std::printf(
                "%s: %zu -> %zu faces (welded %zu vertices; removed %zu degenerate, %zu duplicate faces); %zu "
                "components, %zu border edges, %zu non-manifold edges, %zu non-manifold vertices\n",
                o->out.c_str(), r.input_faces, r.output_faces, r.welded_vertices, r.degenerate_faces, r.duplicate_faces,
                t.components, t.border_edges, t.non_manifold_edges, nm.vertices_split);
            return kOk;
          }};
}

Command add_decimate_command(CLI::App& app) {
  struct Opts {
    std::string in, out, layout, report, provenance;
    std::size_t faces = 0;
    double ratio = 0, max_error = -1;  // -1: not given
    bool cull = false, no_cull = false;
    projector::CullOptions cull_opt = projector::decimation_cull_options();
    std::string shells = "off";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub =
      app.add_subcommand("decimate", "Silhouette-preserving reduction, error judged from the viewing region");
  sub->add_option("IN", o->in, "Input mesh")->required();
  sub->add_option("-o,--output", o->out, "Output mesh")->required();
  auto* f = sub->add_option("--faces", o->faces, "At most this many faces")
                ->check(CLI::Range(std::size_t(1), std::size_t(1) << 40));
  auto* r = sub->add_option("--ratio", o->ratio, "Keep this fraction of the faces")
                ->check(CLI::Validator(
                    [](std::string& s) {
                      double x = 0;
                      return CLI::detail::lexical_cast(s, x) && x > 0 && x <= 1 ? std::string()
                                                                                : "must be above 0 and at most 1";
                    },
                    "(0, 1]"));
  sub->add_option("--max-error-deg", o->max_error,
                  "Stop before a collapse above this angular error (0: only what moves nothing)")
      ->check(CLI::Range(0.0, 180.0));
  f->excludes(r);
  sub->add_option("--layout", o->layout, "Probe layout: its probes, views and walk volumes are the viewing region");
  sub->add_option("--report", o->report, "JSON report");
  sub->add_option("--provenance", o->provenance,
                  "JSON: for each output face, the input faces (file order) it stands for");
  auto* cull = sub->add_flag("--cull", o->cull,
                             "Find the faces no viewer can see: they weigh almost nothing, and what stands for them "
                             "only is dropped at the end (the default with --layout)");
  sub->add_flag("--no-cull", o->no_cull, "With --layout, judge every face (no culling)")->excludes(cull);
  sub->add_option(
         "--cull-ring", o->cull_opt.ring,
         "Rings of hidden faces around the seen ones kept at the end, as a margin (they count toward the target)")
      ->capture_default_str()
      ->check(CLI::Range(0, 16));
  sub->add_option("--cull-samples", o->cull_opt.walk_samples, "Viewpoints sampled in the viewing region for culling")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  sub->add_option("--shells", o->shells,
                  "Retopology shells before decimating: union (closed pieces that touch or overlap become one), "
                  "wrap (clusters of small pieces become their alpha wrap), both, or off; with --faces and a "
                  "layout, each shell is kept where it is better as seen")
      ->capture_default_str()
      ->check(CLI::IsMember({"off", "union", "wrap", "both"}));
  add_verbosity_flags(sub);
  return {sub, [o]() {
            if (o->faces == 0 && o->ratio <= 0 && o->max_error < 0)
              throw UsageError("give --faces N, --ratio R or --max-error-deg E");
            if (o->cull && o->layout.empty()) throw UsageError("--cull needs --layout");
            std::optional<projector::Layout> layout;
            if (!o->layout.empty()) layout = projector::read_layout(o->layout);
            projector::PrepareSetup setup;
            setup.cull_options = o->cull_opt;
            setup.shells = meshprep::shell_options_for(o->shells);  // the name is checked above
            projector::PrepareOptions opt;
            opt.faces = o->faces;
            opt.ratio = o->ratio;
            opt.max_error_deg = o->max_error;
            if (o->cull || o->no_cull) opt.cull = o->cull;     // else: with the layout
            opt.decimate.provenance = !o->provenance.empty();  // only when asked for
            const projector::Prepared p =
                projector::prepare_file(o->in, o->out, layout ? &*layout : nullptr, opt, setup);
            const meshprep::DecimateResult& r = p.decimate;
            const std::size_t target = p.decimate_options.target_faces;
            if (target > 0 && r.output_faces > target)
              meshprep::log::warn("stopped at " + std::to_string(r.output_faces) + " faces, above the target " +
                                  std::to_string(target) + ": " + meshprep::stop_reason_text(r));
            if (!p.shells && layout && target > 0 && r.pieces_removed >= kPiecesRemovedHint)
              meshprep::log::info("note: " + std::to_string(r.pieces_removed) +
                                  " pieces were removed whole at this budget; --shells wrap replaces clusters of "
                                  "small pieces by one surface with their outline, where that is better as seen");
            if (!o->provenance.empty()) meshprep::write_file_atomic(o->provenance, projector::provenance_json(r));
            if (!o->report.empty()) meshprep::write_file_atomic(o->report, projector::prepare_report(p).dump(2) + "\n");
            std::printf("%s: %zu -> %zu faces, max error %.4f deg (%s), %.2f s", o->out.c_str(), p.input_faces,
                        r.output_faces, r.max_error_deg, meshprep::stop_reason_text(r).c_str(), r.seconds);
            if (p.shells)
              std::printf("; shells: %zu unions, %zu wraps (%zu faces for %zu)", p.shells->unions, p.shells->wraps,
                          p.shells->faces_added, p.shells->faces_replaced);
            if (p.cull) std::printf("; culled %zu hidden faces in %.2f s", p.cull->removed_faces, p.seconds.cull);
            std::printf("\n");
            return kOk;
          }};
}

}  // namespace panoprep::cli
