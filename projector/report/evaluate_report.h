// The reports of `panoprep silhouette` and `panoprep score` (CONTRACT.md):
// the same fields for the CLI, `check` and scripts.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"

namespace projector {

/// {"coverage_error", "wrong_surface", "contour_chamfer_deg"} (non-finite as json_number).
nlohmann::json silhouette_metrics_json(double coverage, double wrong_surface, double chamfer_deg);

/// {"dense", "simple", "width", "contour_tolerance_deg", "chamfer_cap_deg", "viewpoints": [{name,
/// position, metrics, contour_f, contour_precision, contour_recall, contour_chamfer_trunc_deg}], "mean",
/// "seconds"}; with `pieces` > 0 also "pieces" (the `pieces` largest shares, the first three metrics),
/// "pieces_with_a_share" and "unattributed".
nlohmann::json silhouette_report_json(const SilhouetteReport& r, const std::string& dense, const std::string& simple,
                                      const SilhouetteOptions& opt, std::size_t pieces = 0);

/// {"mesh", "leave_one_out", "probes": [{name, ws_psnr_db, ssim, fallback_fraction, flip}], "mean", "seconds"}.
nlohmann::json score_report_json(const ScoreReport& r, const std::string& mesh, bool leave_one_out);

}  // namespace projector
