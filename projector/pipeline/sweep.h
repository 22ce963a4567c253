// The speed / accuracy trade of projection, measured (CONTRACT.md `sweep`):
// every combination of the given settings, each scored like `score
// --leave-one-out` (and like `silhouette` against a dense mesh, when given).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "meshprep/mesh.h"
#include "projector/scene/layout.h"

namespace projector {

/// One swept parameter: faces, cull, depth-res, depth-kind, depth-encoding,
/// visibility, probes, spp, image-width. Values as the corresponding flags take them
/// (cull: off | on).
struct SweepParam {
  std::string name;
  std::vector<std::string> values;
};

/// Throws std::invalid_argument (naming the parameter and value) for an
/// unknown name, a bad value, a name given twice or a parameter without
/// values: before anything runs.
void validate_sweep(const std::vector<SweepParam>& params);

struct SweepRow {
  std::vector<std::string> values;  ///< one per parameter, in order
  double seconds = 0;  ///< decimation (with `faces` or `cull`, done once a setting of them, culling included) and the
                       ///< leave-one-out renders
  double peak_mb = 0;  ///< the process's peak so far (VmHWM): a bound, rising row by row
  std::size_t faces = 0;  ///< of the mesh projected
  double ws_psnr_db = 0, fallback_fraction = 0;
  double wrong_surface = -1, contour_chamfer_deg = -1;  ///< -1: no dense mesh to compare with
};

/// "SweepRow[100 lat-long ...: 1.2 s, 300 MB, 100 faces, 24.1 dB, ...]" (the
/// values in parameter order; no dense mesh: the silhouette fields say so).
std::ostream& operator<<(std::ostream& os, const SweepRow& r);

/// Every combination of `params` (the last one varying fastest):
/// `faces` decimates `mesh` (with the layout as viewing region; a count at
/// or above the mesh's keeps it), `cull` on weighs the faces no viewer sees
/// almost nothing in that decimation and drops what stands for them only
/// (as `decimate --cull`; without `faces` it drops the hidden faces alone;
/// culling runs once, its time counted in each row that uses it), `probes` keeps the layout's first N
/// probes (at least 2, for leave one out), depth maps are baked in memory
/// at `depth-res` / `depth-kind` / `depth-encoding` (maps named in the
/// layout are not used), `visibility` is depth or ray, `spp` the samples
/// per pixel along each axis, `image-width` the width the probes' colour
/// images are resampled down to before projection (the held-out probe's
/// own image, the truth, stays as it is; a width at or above the images'
/// keeps them). The layout's probes need colour images.
std::vector<SweepRow> run_sweep(const meshprep::Mesh& mesh, const meshprep::Mesh* dense, const std::string& layout_path,
                                const Layout& layout, const std::vector<SweepParam>& params);

/// The CSV: the parameters, then seconds, peak_mb, faces, ws_psnr_db,
/// wrong_surface, contour_chamfer_deg, fallback_fraction (empty when not
/// measured).
std::string sweep_csv(const std::vector<SweepParam>& params, const std::vector<SweepRow>& rows);

/// Error (WS-MSE = 10^(-WS-PSNR / 10), log scale) against cost (seconds);
/// the Pareto front (no other setting both cheaper and better) joined and
/// filled.
std::string sweep_svg(const std::vector<SweepRow>& rows);

/// Indices of the rows on the Pareto front, by cost.
std::vector<std::size_t> pareto_front(const std::vector<SweepRow>& rows);

}  // namespace projector
