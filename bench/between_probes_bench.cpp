// Projection between the probes: how much better than the naive choice a
// per-pixel choice could be (the oracle), and how much a walk pops. One
// line a case.
//   build/bin/panoprep_bench_between [WIDTH=1024] [STEPS=40] [STEP_M=0.02]
// At every walk view, for the low-poly mesh and the dense one: WS-PSNR of
// the naive choice (the nearest probe that sees the point, bilinear), of
// panoprep's scored best probe, plain blend of 3 (unstructured-lumigraph
// weights) and agreeing blend of 3 (the weights by agreement too,
// blend_weights.h's defaults), the latter with the probes' scene depth (the
// dense mesh's depth maps) and with lookups reprojected by it (+-10 %,
// reproject.h), and of three oracles with the same visibility: per pixel the probe whose sample is nearest the
// reference, the best blend of two probes (the weight that minimises the
// pixel's error), and one probe a 16 x 16 tile (a choice too coarse to fit
// the reference's noise). Then the same variants scored leave-one-out at the
// probes (as advise and score measure), to see whether that ranks them as
// the walk views do. PANOPREP_BLEND_SWEEP=1 adds the agreement's tolerance
// and detail factor around the defaults.
// Popping: frames along a path across the line where the chosen probe
// changes (between probes p0 and p1, STEPS steps of STEP_M metres); per
// step the WS-MSE between consecutive frames of the renderer and of the
// reference renders (the dense mesh shaded at each step, probe images and
// references without ambient occlusion's sampling noise), and their ratio,
// with the share of pixels whose probe changes at each step.
// PANOPREP_POPPING_DIR=D writes each path's per-step CSV and the two frames
// around the step where the most pixels change probe (every frame with
// PANOPREP_POPPING_FRAMES=all); bench/popping_plot.py D SVG draws the CSVs.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_scene.h"
#include "meshprep/util/file.h"
#include "meshprep/util/log.h"
#include "projector/evaluate/image_metrics.h"
#include "projector/raytrace/latlong.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/materials.h"
#include "projector/render/renderer.h"

using namespace projector;

namespace {

/// WS-MSE of two equirect images (colour clamped to [0, 1]) where either
/// has the mesh (alpha > 0) and `mask` is set when given; 0 where none.
double ws_mse(const Image& a, const Image& b, const std::vector<char>* mask = nullptr) {
  std::vector<char> where(std::size_t(a.width) * a.height);
  for (std::size_t i = 0; i < where.size(); ++i)
    where[i] = (a.pixels[i * a.channels + 3] > 0 || b.pixels[i * b.channels + 3] > 0) && (!mask || (*mask)[i]);
  const double db = ws_psnr(a, b, where);
  return std::isfinite(db) ? std::pow(10.0, -db / 10.0) : 0.0;  // +inf: equal; NaN: no pixel
}

double squared(const float* a, const float* b) {
  double s = 0;
  for (int c = 0; c < 3; ++c) {
    const double e = std::clamp(a[c], 0.f, 1.f) - std::clamp(b[c], 0.f, 1.f);
    s += e * e;
  }
  return s;
}

struct Oracles {
  Image best, blend2;
  Image
      tile;  ///< one probe a 16 x 16 tile (where it sees; the scored render elsewhere): a choice that cannot fit noise
};

constexpr int kTile = 16;

/// Per pixel, among the probes that see it (each probe rendered alone,
/// with the renderer's visibility): the one nearest the reference, and the
/// best blend of two; and per 16 x 16 tile, the one probe whose samples are
/// nearest over the tile. Pixels no probe sees keep the scored render's colour.
Oracles oracles(const MultiProbeRenderer& r, const Layout& layout, const Camera& cam, const Image& ref,
                const RenderResult& scored) {
  std::vector<Image> alone;
  std::vector<std::vector<std::int16_t>> chose;
  for (std::size_t k = 0; k < layout.probes.size(); ++k) {
    RenderOptions o;
    for (std::size_t j = 0; j < layout.probes.size(); ++j)
      if (j != k) o.leave_out.push_back(layout.probes[j].name);
    o.filter = LookupFilter::Bilinear;
    RenderResult res = r.render(cam, o);
    alone.push_back(std::move(res.image));
    chose.push_back(std::move(res.probe));
  }
  Oracles out{scored.image, scored.image, scored.image};
  tbb::parallel_for(0, ref.height, [&](int y) {
    std::vector<int> seen;
    for (int x = 0; x < ref.width; ++x) {
      const std::size_t i = std::size_t(y) * ref.width + x;
      seen.clear();
      for (std::size_t k = 0; k < alone.size(); ++k)
        if (chose[k][i] == int(k)) seen.push_back(int(k));
      if (seen.empty()) continue;
      const float* t = ref.at(x, y);
      double best = 1e30, best2 = 1e30;
      for (int k : seen) {
        const float* a = alone[std::size_t(k)].at(x, y);
        const double e = squared(a, t);
        if (e < best) best = e, std::copy(a, a + 3, out.best.at(x, y));
        if (e < best2) best2 = e, std::copy(a, a + 3, out.blend2.at(x, y));
        for (int j : seen) {
          if (j <= k) continue;
          const float* b = alone[std::size_t(j)].at(x, y);
          // The weight w of a in w a + (1 - w) b nearest t, in [0, 1].
          double num = 0, den = 0;
          for (int c = 0; c < 3; ++c) num += (t[c] - b[c]) * (a[c] - b[c]), den += (a[c] - b[c]) * (a[c] - b[c]);
          const double w = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 1.0;
          float mix[3];
          for (int c = 0; c < 3; ++c) mix[c] = float(w * a[c] + (1 - w) * b[c]);
          const double em = squared(mix, t);
          if (em < best2) best2 = em, std::copy(mix, mix + 3, out.blend2.at(x, y));
        }
      }
    }
  });
  const int tx = (ref.width + kTile - 1) / kTile, ty = (ref.height + kTile - 1) / kTile;
  tbb::parallel_for(0, tx * ty, [&](int t) {
    const int x0 = (t % tx) * kTile, y0 = (t / tx) * kTile;
    const int x1 = std::min(x0 + kTile, ref.width), y1 = std::min(y0 + kTile, ref.height);
    int best_k = -1;
    double best = 1e30;
    for (std::size_t k = 0; k < alone.size(); ++k) {
      double e = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = std::size_t(y) * ref.width + x;
          e += squared(chose[k][i] == int(k) ? alone[k].at(x, y) : scored.image.at(x, y), ref.at(x, y));
        }
      if (e < best) best = e, best_k = int(k);
    }
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        if (chose[std::size_t(best_k)][std::size_t(y) * ref.width + x] == best_k) {
          const float* a = alone[std::size_t(best_k)].at(x, y);
          std::copy(a, a + 3, out.tile.at(x, y));
        }
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  meshprep::log::set_level(meshprep::log::Level::Quiet);
  const int width = argc > 1 ? std::atoi(argv[1]) : 1024;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 40;
  const double step_m = argc > 3 ? std::atof(argv[3]) : 0.02;
  const BenchScene bs = build_bench_scene(width);
  std::printf("setup: %zu reference images of %d x %d in %.1f s\n", bs.colors.size() + bs.view_refs.size(), width,
              width / 2, bs.seconds);
  RenderOptions naive, best, blend, agreeing, reprojected;
  naive.nearest_probe = true;
  naive.filter = LookupFilter::Bilinear;
  blend.blend_k = 3;
  blend.agreement.agree = 0;
  agreeing.blend_k = 3;
  reprojected = agreeing;
  reprojected.reproject = 0.1;
  struct Variant {
    std::string label;
    RenderOptions o;
    bool scene_depth = false;  ///< with the probes' scene depth maps (of the dense mesh)
  };
  std::vector<Variant> variants = {{"naive", naive},
                                   {"scored best probe", best},
                                   {"scored blend of 3", blend},
                                   {"agreeing blend of 3", agreeing},
                                   {"agreeing, scene depth", agreeing, true},
                                   {"and reprojected", reprojected, true}};
  // PANOPREP_BLEND_SWEEP=1: the agreement's tolerance and detail factor around the defaults.
  if (std::getenv("PANOPREP_BLEND_SWEEP"))
    for (float agree : {0.05f, 0.1f, 0.2f})
      for (float detail : {0.0f, 1.0f, 2.0f, 3.0f, 4.0f}) {
        RenderOptions o = agreeing;
        o.agreement = {agree, detail};
        char label[64];
        std::snprintf(label, sizeof label, "agree %.2f detail %.0f", agree, detail);
        variants.push_back({label, o});
      }
  const std::size_t kShown = 6;  // the columns of the mean line
  Camera cam;
  cam.width = width;
  RendererOptions setup;
  setup.bake_res = std::max(2048, width);
  // The offline render's own depth: the dense mesh's, at the depth maps' width.
  const RayScene dense_scene(bs.dense.mesh);
  std::vector<DepthMap> scene_depths;
  for (const Probe& p : bs.layout.probes)
    scene_depths.push_back(bake_depth(dense_scene, p.position, DepthKind::LatLong, setup.bake_res));
  for (const samples::SampleScene* m : {&bs.low, &bs.dense}) {
    const char* name = m == &bs.low ? "low" : "dense";
    const MultiProbeRenderer plain_r(m->mesh, bs.layout, bs.colors, {}, setup);
    const MultiProbeRenderer depth_r(m->mesh, bs.layout, bs.colors, {}, setup, scene_depths);
    auto renderer = [&](const Variant& v) -> const MultiProbeRenderer& { return v.scene_depth ? depth_r : plain_r; };
    // Naive, panoprep and the oracles at every walk view.
    std::vector<double> sum(variants.size() + 3, 0.0);
    const std::size_t no = variants.size();  // the oracles' sums follow the variants'
    for (std::size_t v = 0; v < bs.layout.views.size(); ++v) {
      cam.position = bs.layout.views[v];
      std::string line;
      for (std::size_t i = 0; i < variants.size(); ++i) {
        const double q = hit_ws_psnr(renderer(variants[i]).render(cam, variants[i].o).image, bs.view_refs[v]);
        sum[i] += q / bs.layout.views.size();
        char b[64];
        std::snprintf(b, sizeof b, "  %s %.2f", variants[i].label.c_str(), q);
        line += b;
      }
      const Oracles o = oracles(plain_r, bs.layout, cam, bs.view_refs[v], plain_r.render(cam, best));
      const double qb = hit_ws_psnr(o.best, bs.view_refs[v]), q2 = hit_ws_psnr(o.blend2, bs.view_refs[v]);
      const double qt = hit_ws_psnr(o.tile, bs.view_refs[v]);
      sum[no] += qb / bs.layout.views.size();
      sum[no + 1] += q2 / bs.layout.views.size();
      sum[no + 2] += qt / bs.layout.views.size();
      std::printf("between %-5s view %zu:%s  oracle probe %.2f  oracle blend of 2 %.2f  oracle probe a tile %.2f dB\n",
                  name, v, line.c_str(), qb, q2, qt);
    }
    std::printf(
        "between %-5s mean: naive %.2f, scored best %.2f, blend of 3 %.2f, agreeing blend of 3 %.2f, agreeing with "
        "scene depth %.2f, and reprojected %.2f, oracle probe %.2f, oracle blend %.2f, oracle probe a tile %.2f dB; "
        "over naive: best %+.2f, blend %+.2f, agreeing %+.2f, with scene depth %+.2f, reprojected %+.2f dB\n",
        name, sum[0], sum[1], sum[2], sum[3], sum[4], sum[5], sum[no], sum[no + 1], sum[no + 2], sum[1] - sum[0],
        sum[2] - sum[0], sum[3] - sum[0], sum[4] - sum[0], sum[5] - sum[0]);
    for (std::size_t i = kShown; i < no; ++i)
      std::printf("between %-5s mean %s: %.2f dB (%+.2f over naive)\n", name, variants[i].label.c_str(), sum[i],
                  sum[i] - sum[0]);
    // Leave-one-out at the probes (what advise and score measure) for each
    // variant: whether it ranks them as the walk views do.
    std::string loo_line;
    for (std::size_t i = 0; i < kShown; ++i) {
      double loo = 0;
      for (std::size_t k = 0; k < bs.layout.probes.size(); ++k) {
        RenderOptions o = variants[i].o;
        o.leave_out = {bs.layout.probes[k].name};
        cam.position = bs.layout.probes[k].position;
        loo += hit_ws_psnr(renderer(variants[i]).render(cam, o).image, bs.probe_truth[k]) / bs.layout.probes.size();
      }
      char b[96];
      std::snprintf(b, sizeof b, "%s %s %.2f", i ? "," : "", variants[i].label.c_str(), loo);
      loo_line += b;
    }
    std::printf("leave-one-out %-5s mean over the probes:%s dB\n", name, loo_line.c_str());
  }
  // Popping along a path across the p0 / p1 bisector (x = z), centred on
  // walk view 1. Probe images and references without ambient occlusion:
  // its per-pixel sampling noise moves with the camera and would count as
  // change in every reference frame.
  const glm::dvec3 mid = bs.layout.views[1], dir = glm::normalize(glm::dvec3(1, 0, -1));
  const MaterialSampler mats(bs.dense.mesh);
  ShadeOptions smooth = bs.shade;
  smooth.ao_rays = 0;
  std::vector<ProbeImage> colors;
  for (const Probe& p : bs.layout.probes) {
    cam.position = p.position;
    colors.emplace_back(render_shaded(dense_scene, mats, cam, smooth));
  }
  std::vector<Image> refs;
  for (int i = 0; i <= steps; ++i) {
    cam.position = mid + dir * ((i - 0.5 * steps) * step_m);
    refs.push_back(render_shaded(dense_scene, mats, cam, smooth));
  }
  for (const samples::SampleScene* m : {&bs.low, &bs.dense}) {
    const char* name = m == &bs.low ? "low" : "dense";
    const MultiProbeRenderer plain_r(m->mesh, bs.layout, colors, {}, setup);
    const MultiProbeRenderer depth_r(m->mesh, bs.layout, colors, {}, setup, scene_depths);
    for (std::size_t vi = 0; vi < kShown; ++vi) {
      const Variant& v = variants[vi];
      std::vector<Image> frames;
      std::vector<std::vector<std::int16_t>> chosen;
      for (int i = 0; i <= steps; ++i) {
        cam.position = mid + dir * ((i - 0.5 * steps) * step_m);
        RenderResult res = (v.scene_depth ? depth_r : plain_r).render(cam, v.o);
        frames.push_back(std::move(res.image));
        chosen.push_back(std::move(res.probe));
      }
      double worst = 0, mean = 0, most_switched = 0, ratio_at_switch = 0, worst_local = 0;
      int worst_step = 0, switch_step = 0;
      std::string csv = "step,renderer_ws_mse,reference_ws_mse,ratio,switched_fraction,ratio_over_switched\n";
      for (int i = 0; i < steps; ++i) {
        const std::size_t a = std::size_t(i), b = a + 1;
        const double ours = ws_mse(frames[a], frames[b]), ref = ws_mse(refs[a], refs[b]);
        const double ratio = ours / std::max(ref, 1e-12);
        std::size_t hit = 0, switched = 0;
        std::vector<char> changed(chosen[a].size(), 0);
        for (std::size_t px = 0; px < chosen[a].size(); ++px)
          if (chosen[a][px] >= 0 || chosen[b][px] >= 0) {
            ++hit;
            changed[px] = chosen[a][px] != chosen[b][px];
            switched += changed[px];
          }
        const double sw = hit ? double(switched) / hit : 0.0;
        // Over the pixels that changed probe alone: what a viewer sees pop.
        const double local =
            switched ? ws_mse(frames[a], frames[b], &changed) / std::max(ws_mse(refs[a], refs[b], &changed), 1e-12)
                     : 0.0;
        worst_local = std::max(worst_local, local);
        mean += ratio / steps;
        if (ratio > worst) worst = ratio, worst_step = i;
        if (sw > most_switched) most_switched = sw, switch_step = i, ratio_at_switch = ratio;
        char line[160];
        std::snprintf(line, sizeof line, "%d,%.6g,%.6g,%.4f,%.5f,%.4f\n", i, ours, ref, ratio, sw, local);
        csv += line;
      }
      std::printf(
          "popping %-5s %-19s %d steps of %.0f cm: largest ratio %.2f (step %d), mean %.2f; most pixels "
          "switching probe: %.1f %% at step %d, ratio there %.2f; over the switching pixels alone, largest %.2f\n",
          name, v.label.c_str(), steps, 100 * step_m, worst, worst_step, mean, 100 * most_switched, switch_step,
          ratio_at_switch, worst_local);
      if (const char* dir_out = std::getenv("PANOPREP_POPPING_DIR")) {
        const std::string stem = std::string(dir_out) + "/" + name + "_" +
                                 (v.o.nearest_probe         ? "naive"
                                  : v.o.blend_k <= 1        ? "best"
                                  : v.o.reproject > 0       ? "reprojected"
                                  : v.scene_depth           ? "agree3depth"
                                  : v.o.agreement.agree > 0 ? "agree3"
                                                            : "blend3");
        std::filesystem::create_directories(dir_out);
        meshprep::write_file_atomic(stem + ".csv", csv);
        // Every frame with PANOPREP_POPPING_FRAMES=all, else the two around the busiest step.
        const bool all = std::getenv("PANOPREP_POPPING_FRAMES") != nullptr;
        for (int i = all ? 0 : switch_step; i <= (all ? steps : switch_step + 1); ++i)
          write_image(stem + "_step" + std::to_string(i) + ".png", rgb_only(frames[std::size_t(i)]));
      }
    }
  }
  return 0;
}
