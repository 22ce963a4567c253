#include "projector/report/evaluate_report.h"

#include <algorithm>

#include "projector/report/json_number.h"

namespace projector {

nlohmann::json silhouette_metrics_json(double coverage, double wrong_surface, double chamfer_deg) {
  return {{"coverage_error", json_number(coverage)},
          {"wrong_surface", json_number(wrong_surface)},
          {"contour_chamfer_deg", json_number(chamfer_deg)}};
}

namespace {

/// A viewpoint's (or the mean's) metrics, with the contour F-score and the truncated chamfer.
nlohmann::json metrics_of(const ViewpointSilhouette& v) {
  nlohmann::json j = silhouette_metrics_json(v.coverage_error, v.wrong_surface, v.contour_chamfer_deg);
  j["contour_f"] = json_number(v.contour_f);
  j["contour_precision"] = json_number(v.contour_precision);
  j["contour_recall"] = json_number(v.contour_recall);
  j["contour_chamfer_trunc_deg"] = json_number(v.contour_chamfer_trunc_deg);
  return j;
}

nlohmann::json pieces_json(const SilhouetteReport& r, std::size_t n) {
  nlohmann::json pieces = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min(n, r.pieces.size()); ++i) {
    const PieceSilhouette& p = r.pieces[i];
    nlohmann::json j = silhouette_metrics_json(p.coverage_error, p.wrong_surface, p.contour_chamfer_deg);
    j["piece"] = p.piece;
    j["faces"] = p.faces;
    j["bounds"] = {{"min", {p.bounds.min.x, p.bounds.min.y, p.bounds.min.z}},
                   {"max", {p.bounds.max.x, p.bounds.max.y, p.bounds.max.z}}};
    pieces.push_back(j);
  }
  return pieces;
}

nlohmann::json probe_score_json(const ProbeScore& p) {
  return {{"name", p.name},
          {"ws_psnr_db", json_number(p.ws_psnr_db)},
          {"ssim", json_number(p.ssim)},
          {"fallback_fraction", json_number(p.fallback_fraction)},
          {"flip", json_number(p.flip)}};
}

}  // namespace

nlohmann::json silhouette_report_json(const SilhouetteReport& r, const std::string& dense, const std::string& simple,
                                      const SilhouetteOptions& opt, std::size_t pieces) {
  nlohmann::json vps = nlohmann::json::array();
  for (const auto& v : r.viewpoints) {
    nlohmann::json j = metrics_of(v);
    j["name"] = v.name;
    j["position"] = {v.position.x, v.position.y, v.position.z};
    vps.push_back(j);
  }
  nlohmann::json report = {{"dense", dense},
                           {"simple", simple},
                           {"width", opt.width},
                           {"contour_tolerance_deg", opt.contour_tolerance_deg},
                           {"chamfer_cap_deg", opt.chamfer_cap_deg},
                           {"viewpoints", vps},
                           {"mean", metrics_of(r.mean)},
                           {"seconds", r.seconds}};
  if (pieces > 0) {
    report["pieces"] = pieces_json(r, pieces);
    report["pieces_with_a_share"] = r.pieces.size();
    const ViewpointSilhouette& u = r.unattributed;
    report["unattributed"] = silhouette_metrics_json(u.coverage_error, u.wrong_surface, u.contour_chamfer_deg);
  }
  return report;
}

nlohmann::json score_report_json(const ScoreReport& r, const std::string& mesh, bool leave_one_out) {
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& p : r.probes) probes.push_back(probe_score_json(p));
  return {{"mesh", mesh},
          {"leave_one_out", leave_one_out},
          {"probes", probes},
          {"mean", probe_score_json(r.mean)},
          {"seconds", r.seconds}};
}

}  // namespace projector
