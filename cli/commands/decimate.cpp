// panoprep clean IN -o OUT, panoprep decimate IN -o OUT (--faces N | --ratio R | --max-error-deg E)
#include <chrono>
#include <cstdio>
#include <sstream>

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
#include "meshprep/util/memory.h"
#include "projector/raytrace/cull.h"
#include "projector/scene/layout.h"
#include "projector/scene/viewing_region.h"

namespace panoprep::cli {

namespace {
nlohmann::json clean_json(const meshprep::CleanReport& c) {
  return {{"input_vertices", c.input_vertices},   {"input_faces", c.input_faces},
          {"welded_vertices", c.welded_vertices}, {"degenerate_faces", c.degenerate_faces},
          {"duplicate_faces", c.duplicate_faces}, {"unreferenced_vertices", c.unreferenced_vertices},
          {"output_vertices", c.output_vertices}, {"output_faces", c.output_faces}};
}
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
              nlohmann::json j = clean_json(r);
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
    bool cull = false;
    projector::CullOptions cull_opt = projector::decimation_cull_options();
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
  sub->add_flag("--cull", o->cull,
                "With a layout, find the faces no viewer can see: they weigh almost nothing, and what stands for "
                "them only is dropped at the end");
  sub->add_option(
         "--cull-ring", o->cull_opt.ring,
         "Rings of hidden faces around the seen ones kept at the end, as a margin (they count toward the target)")
      ->capture_default_str()
      ->check(CLI::Range(0, 16));
  sub->add_option("--cull-samples", o->cull_opt.walk_samples, "Viewpoints sampled in the viewing region for culling")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  add_verbosity_flags(sub);
  return {sub, [o]() {
            if (o->faces == 0 && o->ratio <= 0 && o->max_error < 0)
              throw UsageError("give --faces N, --ratio R or --max-error-deg E");
            meshprep::DecimateOptions d;
            projector::Layout l;
            if (!o->layout.empty()) {
              l = projector::read_layout(o->layout);
              d.viewing = projector::to_viewing_region(l);
            }
            // Each stage's wall time goes into the report: the whole process is what users wait for.
            using Clock = std::chrono::steady_clock;
            auto t = Clock::now();
            auto lap = [&t] {
              const auto now = Clock::now();
              const double s = std::chrono::duration<double>(now - t).count();
              t = now;
              return s;
            };
            meshprep::Mesh m = meshprep::read_mesh(o->in);
            const double read_s = lap();
            const meshprep::CleanReport c = meshprep::clean(m);
            if (m.face_count() == 0) throw meshprep::InputError(o->in, "no faces are left after cleaning");
            const double clean_s = lap();
            // -v: what each stage was given and achieved (formatted only then).
            auto show = [](const auto& x) {
              if (meshprep::log::level() < meshprep::log::Level::Verbose) return;
              std::ostringstream s;
              s << x;
              meshprep::log::debug(s.str());
            };
            show(c);
            const std::size_t input = c.input_faces;
            projector::CullReport cr;
            if (o->cull && o->layout.empty()) throw UsageError("--cull needs --layout");
            const bool cull = o->cull;
            if (cull) {
              show(o->cull_opt);
              // Left in the mesh: cut out, they left borders the
              // decimation had to hold (docs/decimation.md).
              projector::HiddenFaces h = projector::hidden_faces(m, l, o->cull_opt, &cr);
              d.hidden_sources = std::move(h.sources);
              d.hidden_margin = std::move(h.margin);
              show(cr);
            }
            const double cull_s = lap();
            if (o->faces > 0) d.target_faces = o->faces;
            if (o->ratio > 0) d.target_faces = std::max<std::size_t>(1, std::size_t(o->ratio * double(input)));
            if (o->max_error >= 0) d.max_error_deg = o->max_error;
            d.provenance = !o->provenance.empty();  // only when asked for
            show(d);
            const meshprep::DecimateResult r = meshprep::decimate(m, d);
            const double decimate_s = lap();
            show(r);
            meshprep::write_mesh(m, o->out);
            const double write_s = lap();
            if (d.target_faces > 0 && r.output_faces > d.target_faces)
              meshprep::log::warn("stopped at " + std::to_string(r.output_faces) + " faces, above the target " +
                                  std::to_string(d.target_faces) + ": " + r.stop_reason);
            if (!o->provenance.empty()) {
              std::string out = "{\"output_faces\": " + std::to_string(r.output_faces) + ", \"sources\": [";
              for (std::size_t i = 0; i + 1 < r.sources_start.size(); ++i) {
                out += i ? ",\n[" : "\n[";
                for (std::uint32_t k = r.sources_start[i]; k < r.sources_start[i + 1]; ++k) {
                  if (k > r.sources_start[i]) out += ',';
                  out += std::to_string(r.sources[k]);
                }
                out += ']';
              }
              meshprep::write_file_atomic(o->provenance, out + "]}\n");
            }
            if (!o->report.empty()) {
              nlohmann::json j = {{"input_faces", input},
                                  {"output_faces", r.output_faces},
                                  {"target_faces", d.target_faces},
                                  {"max_error_deg", r.max_error_deg},
                                  {"collapses", r.collapses},
                                  {"pieces_removed", r.pieces_removed},
                                  {"passes", r.passes},
                                  {"non_manifold_vertices_split", r.vertices_split},
                                  {"thin_pieces", r.thin_pieces},
                                  {"hidden_dropped", r.hidden_dropped},
                                  {"spanning_faces", r.spanning_faces},
                                  {"sorted_spatially", r.sorted_spatially},
                                  {"stop_reason", r.stop_reason},
                                  {"seconds", r.seconds},
                                  {"clean", clean_json(c)}};
              j["stage_seconds"] = {{"read", read_s},   {"clean", clean_s},
                                    {"cull", cull_s},   {"decimate", decimate_s},
                                    {"write", write_s}, {"total", read_s + clean_s + cull_s + decimate_s + write_s}};
              j["peak_memory_mb"] = meshprep::peak_memory_mb();
              if (cull)
                j["cull"] = {{"viewpoints", cr.viewpoints},
                             {"hidden_faces", cr.removed_faces},
                             {"found_by_images", cr.found_by_images},
                             {"found_by_face_rays", cr.found_by_face_rays},
                             {"face_rays", cr.face_rays},
                             {"spared_by_solids", cr.spared_by_solids},
                             {"kept_by_ring", cr.kept_by_ring},
                             {"seconds", cr.seconds}};
              meshprep::write_file_atomic(o->report, j.dump(2) + "\n");
            }
            std::printf("%s: %zu -> %zu faces, max error %.4f deg (%s), %.2f s\n", o->out.c_str(), input,
                        r.output_faces, r.max_error_deg, r.stop_reason.c_str(), r.seconds);
            return kOk;
          }};
}

}  // namespace panoprep::cli
