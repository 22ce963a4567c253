// panoprep silhouette DENSE SIMPLE and panoprep score MESH
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/parse.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/report/evaluate_report.h"

namespace panoprep::cli {

namespace {
/// `--pieces N`: the N largest shares, printed.
void print_pieces(const projector::SilhouetteReport& r, std::size_t n) {
  for (std::size_t i = 0; i < std::min(n, r.pieces.size()); ++i) {
    const projector::PieceSilhouette& p = r.pieces[i];
    const glm::dvec3 c = p.bounds.center();
    std::printf("  piece %u (%zu faces, centre %.2f %.2f %.2f): chamfer %.5f deg, coverage %.6f, wrong surface %.6f\n",
                p.piece, p.faces, c.x, c.y, c.z, p.contour_chamfer_deg, p.coverage_error, p.wrong_surface);
  }
}
}  // namespace

Command add_silhouette_command(CLI::App& app) {
  struct Opts {
    std::string dense, simple, layout, report;
    projector::SilhouetteOptions s;
    double max_coverage = -1, max_wrong = -1, max_chamfer = -1;
    std::size_t pieces = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("silhouette", "Silhouette error of a simplified mesh against the dense one");
  sub->add_option("DENSE", o->dense, "The dense (reference) mesh")->required();
  sub->add_option("SIMPLE", o->simple, "The simplified mesh")->required();
  sub->add_option("--layout", o->layout, "Probe layout: its probes and views are the viewpoints")->required();
  sub->add_option("--report", o->report, "JSON report")->required();
  sub->add_option("--width", o->s.width, "Width of the 360 depth renders")
      ->capture_default_str()
      ->check(CLI::Range(16, 16384));
  sub->add_option("--walk-samples", o->s.walk_samples, "Extra viewpoints sampled in the walk volumes")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  sub->add_option("--images", o->s.images_dir, "Folder for <viewpoint>_diff.png and <viewpoint>_contours.png");
  sub->add_option("--contour-tolerance-deg", o->s.contour_tolerance_deg,
                  "The boundary F-score's tolerance: contour pixels matched within this angle")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  sub->add_option("--chamfer-cap-deg", o->s.chamfer_cap_deg, "The truncated chamfer's cap on each distance")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  sub->add_option("--pieces", o->pieces,
                  "Charge the errors to the dense mesh's connected pieces; report the N with the largest shares")
      ->check(CLI::Range(std::size_t(1), std::size_t(1) << 30));
  sub->add_option("--max-coverage-error", o->max_coverage, "Exit 1 when the mean is above")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--max-wrong-surface", o->max_wrong, "Exit 1 when the mean is above")->check(CLI::Range(0.0, 1.0));
  sub->add_option("--max-contour-chamfer-deg", o->max_chamfer, "Exit 1 when the mean is above")
      ->check(CLI::Range(0.0, 180.0));
  add_verbosity_flags(sub);
  return {sub, [o]() {
            if (o->s.width % 2) throw UsageError("--width must be even");
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh dense = meshprep::read_mesh(o->dense), simple = meshprep::read_mesh(o->simple);
            o->s.by_piece = o->pieces > 0;
            const projector::SilhouetteReport r = projector::silhouette(dense, simple, layout, o->s);
            const nlohmann::json report = projector::silhouette_report_json(r, o->dense, o->simple, o->s, o->pieces);
            std::printf(
                "%zu viewpoints: coverage error %.4f, wrong surface %.4f, contour chamfer %.3f deg, contour F %.3f\n",
                r.viewpoints.size(), r.mean.coverage_error, r.mean.wrong_surface, r.mean.contour_chamfer_deg,
                r.mean.contour_f);
            if (o->s.by_piece) print_pieces(r, o->pieces);
            meshprep::write_file_atomic(o->report, report.dump(2) + "\n");
            const bool fail = (o->max_coverage >= 0 && r.mean.coverage_error > o->max_coverage) ||
                              (o->max_wrong >= 0 && r.mean.wrong_surface > o->max_wrong) ||
                              (o->max_chamfer >= 0 && r.mean.contour_chamfer_deg > o->max_chamfer);
            return fail ? kCheckFailed : kOk;
          }};
}

Command add_score_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, report;
    projector::ScoreOptions s;
    double min_psnr = -1, min_ssim = -1, max_fallback = -1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("score", "Renders at each probe and compares with its colour image");
  sub->add_option("MESH", o->mesh, "The mesh to project (usually the simplified one)")->required();
  sub->add_option("--layout", o->layout, "Probe layout with colour images")->required();
  sub->add_option("--report", o->report, "JSON report")->required();
  sub->add_flag("--leave-one-out", o->s.leave_one_out, "Render each probe without that probe");
  sub->add_option("--images", o->s.images_dir, "Folder for <probe>.exr renders and <probe>_error.png heatmaps");
  add_choice(sub, "--visibility", o->s.renderer.visibility, "Visibility", projector::kVisibilityNames);
  sub->add_option("--blend", o->s.render.blend_k, "Blend the best K probes")
      ->capture_default_str()
      ->check(CLI::Range(1, 7));
  add_agreement_options(sub, o->s.render.agreement);
  add_reproject_option(sub, o->s.render.reproject);
  sub->add_option("--min-ws-psnr", o->min_psnr, "Exit 1 when the mean WS-PSNR (dB) is below");
  sub->add_option("--min-ssim", o->min_ssim, "Exit 1 when the mean SSIM is below")->check(CLI::Range(-1.0, 1.0));
  sub->add_option("--max-fallback", o->max_fallback, "Exit 1 when the mean fallback fraction is above")
      ->check(CLI::Range(0.0, 1.0));
  add_verbosity_flags(sub);
  return {sub, [o]() {
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh);
            const projector::ScoreReport r = projector::score(mesh, o->layout, layout, o->s);
            const nlohmann::json report = projector::score_report_json(r, o->mesh, o->s.leave_one_out);
            meshprep::write_file_atomic(o->report, report.dump(2) + "\n");
            std::printf("%zu probes%s: WS-PSNR %.2f dB, SSIM %.4f, FLIP %.4f, fallback %.2f %%\n", r.probes.size(),
                        o->s.leave_one_out ? " (leave-one-out)" : "", r.mean.ws_psnr_db, r.mean.ssim, r.mean.flip,
                        100 * r.mean.fallback_fraction);
            const bool fail = (o->min_psnr >= 0 && !(r.mean.ws_psnr_db >= o->min_psnr)) ||
                              (o->min_ssim > -1 && !(r.mean.ssim >= o->min_ssim)) ||
                              (o->max_fallback >= 0 && r.mean.fallback_fraction > o->max_fallback);
            return fail ? kCheckFailed : kOk;
          }};
}

}  // namespace panoprep::cli
