#include "projector/evaluate/score.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "meshprep/error.h"
#include "meshprep/util/log.h"
#include "meshprep/util/progress.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/flip.h"
#include "projector/evaluate/image_metrics.h"
#include "projector/raytrace/latlong.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const ScoreOptions& o) {
  os << "ScoreOptions[" << (o.leave_one_out ? "leave one out" : "every probe");
  if (!o.images_dir.empty()) os << ", images in " << o.images_dir;
  if (!o.image_metrics) os << ", WS-PSNR only";
  return os << ", " << o.renderer << ", " << o.render << "]";
}

std::ostream& operator<<(std::ostream& os, const ProbeScore& p) {
  return os << p.name << ": WS-PSNR " << p.ws_psnr_db << " dB, SSIM " << p.ssim << ", FLIP " << p.flip << ", fallback "
            << p.fallback_fraction;
}

std::ostream& operator<<(std::ostream& os, const ScoreReport& r) {
  return os << "ScoreReport[" << r.probes.size() << " probes, " << r.mean << ", " << r.seconds << " s]";
}

ScoreReport score(const meshprep::Mesh& mesh, const std::string& layout_path, const Layout& layout,
                  const ScoreOptions& opt) {
  const meshprep::Timer t0;
  std::vector<int> scored;
  for (std::size_t k = 0; k < layout.probes.size(); ++k) {
    if (layout.probes[k].color.empty())
      meshprep::log::warn("probe " + layout.probes[k].name + " has no colour image: not scored");
    else
      scored.push_back(static_cast<int>(k));
  }
  if (scored.empty()) throw meshprep::InputError(layout_path, "no probe has a colour image to score against");
  const MultiProbeRenderer renderer(mesh, layout, opt.renderer);
  if (!opt.images_dir.empty()) std::filesystem::create_directories(opt.images_dir);
  ScoreReport rep;
  double pooled_se = 0, pooled_w = 0;
  meshprep::Progress progress("score", scored.size());
  for (int k : scored) {
    const Probe& p = layout.probes[k];
    const Image truth = read_image(p.color);
    Camera cam;
    cam.position = p.position;
    cam.width = truth.width;
    if (truth.width != 2 * truth.height)
      throw meshprep::InputError(p.color, "a probe image must be twice as wide as high");
    RenderOptions ro = opt.render;
    if (opt.leave_one_out) ro.leave_out.push_back(p.name);
    const RenderResult res = renderer.render(cam, ro);
    const std::vector<char> mask = coverage_mask(res.image);
    ProbeScore s;
    s.name = p.name;
    s.ws_psnr_db = ws_psnr(res.image, truth, mask);
    s.fallback_fraction = res.fallback_fraction;
    FlipResult fl;
    if (opt.image_metrics) {
      s.ssim = ssim(res.image, truth, mask).mean;
      fl = flip(truth, res.image, 0.0, mask);
      s.flip = fl.mean;
    }
    // Pooled over all probes for the mean WS-PSNR (the mean of dB values
    // would let one perfect probe hide the others).
    for (int y = 0; y < truth.height; ++y) {
      const double w = latlong_row_weight(y, truth.height);
      for (int x = 0; x < truth.width; ++x) {
        if (!mask[std::size_t(y) * truth.width + x]) continue;
        for (int c = 0; c < 3; ++c) {
          const double e = std::clamp(res.image.at(x, y)[c], 0.f, 1.f) -
                           std::clamp(truth.at(x, y)[std::min(c, truth.channels - 1)], 0.f, 1.f);
          pooled_se += w * e * e;
        }
        pooled_w += 3 * w;
      }
    }
    if (!opt.images_dir.empty()) {
      write_image((std::filesystem::path(opt.images_dir) / (p.name + ".exr")).string(), res.image);
      write_image((std::filesystem::path(opt.images_dir) / (p.name + "_error.png")).string(),
                  heatmap(abs_error(res.image, truth), 0.0f, 0.25f, mask));
      if (opt.image_metrics)
        write_image((std::filesystem::path(opt.images_dir) / (p.name + "_flip.png")).string(),
                    heatmap(fl.map, 0.0f, 1.0f, mask));
    }
    rep.probes.push_back(s);
    progress.advance();
  }
  rep.mean.name = "mean";
  rep.mean.ws_psnr_db =
      pooled_w > 0 ? (pooled_se > 0 ? 10.0 * std::log10(pooled_w / pooled_se) : std::numeric_limits<double>::infinity())
                   : std::numeric_limits<double>::quiet_NaN();
  for (const auto& s : rep.probes) {
    rep.mean.ssim += s.ssim / rep.probes.size();
    rep.mean.fallback_fraction += s.fallback_fraction / rep.probes.size();
    rep.mean.flip += s.flip / rep.probes.size();
  }
  rep.seconds = t0.seconds();
  return rep;
}

}  // namespace projector
