// Image scores of a mesh projected from the probes (CONTRACT.md `score`):
// render at each probe (with leave_one_out, without that probe) and compare
// with the probe's colour image over the pixels where the mesh is hit.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "meshprep/mesh.h"
#include "projector/render/renderer.h"
#include "projector/scene/layout.h"

namespace projector {

struct ScoreOptions {
  bool leave_one_out = false;
  std::string images_dir;    ///< when set: <probe>.exr (the render), <probe>_error.png and <probe>_flip.png (heatmaps)
  RendererOptions renderer;  ///< the one renderer every probe is rendered with
  RenderOptions render;      ///< each render's (leave_one_out adds the probe to its leave_out)
  /// false: WS-PSNR and fallback only, SSIM and FLIP left 0 (FLIP costs
  /// more than the render; sweep and advise need neither).
  bool image_metrics = true;
};

struct ProbeScore {
  std::string name;
  double ws_psnr_db = 0;  ///< +inf when the render equals the image
  double ssim = 0;
  double fallback_fraction = 0;
  double flip = 0;  ///< mean LDR-FLIP (0: equal .. 1), at the image's own pixels per degree
};

struct ScoreReport {
  std::vector<ProbeScore> probes;
  ProbeScore mean;  ///< name "mean"; WS-PSNR from the pooled squared error
  double seconds = 0;
};

std::ostream& operator<<(std::ostream& os, const ScoreOptions& o);
/// "name: WS-PSNR ... dB, SSIM ..., FLIP ..., fallback ...".
std::ostream& operator<<(std::ostream& os, const ProbeScore& p);
/// The mean, the probes scored and the time.
std::ostream& operator<<(std::ostream& os, const ScoreReport& r);

/// Probes without a colour image are skipped (with a warning); a layout
/// with none is an InputError.
ScoreReport score(const meshprep::Mesh& mesh, const std::string& layout_path, const Layout& layout,
                  const ScoreOptions& opt);

}  // namespace projector
