// The multiprobe renderer on the sample plaza: speed side by side with bare
// Embree primary rays on the same mesh and camera, and quality at the walk
// views (between probes) against the reference renders, side by side with the
// naive choice "nearest visible probe, bilinear lookup". One line a case.
//   build/bin/panoprep_bench_render [WIDTH=2048]
// Environment: PANOPREP_RAY_VARIANTS=1 adds exact-ray visibility variants,
// PANOPREP_SWEEP_WEIGHTS=1 a sweep of the score weights, PANOPREP_SPEED_ONLY=1
// skips the quality cases (for profiling the pixel loop).
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_scene.h"
#include "meshprep/util/log.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/image_metrics.h"
#include "projector/raytrace/latlong.h"
#include "projector/render/reference.h"
#include "projector/render/renderer.h"
#include "samples/sample_scene.h"

using namespace projector;

namespace {

/// Bare Embree: one primary ray a pixel of the same camera, nothing else;
/// one at a time, or a row's in packets of 16 (as the renderer traces them).
double bare_rays_seconds(const RayScene& scene, const Camera& cam, bool packets, std::size_t* hits) {
  const int W = cam.width, H = cam.image_height();
  std::vector<char> hit(std::size_t(W) * H);
  const meshprep::Timer t0;
  tbb::parallel_for(0, H, [&](int y) {
    std::vector<glm::dvec3> o(static_cast<std::size_t>(W)), d(o.size());
    std::vector<Hit> h(packets ? o.size() : 0);
    for (int x = 0; x < W; ++x) {
      cam.ray(x + 0.5, y + 0.5, o[std::size_t(x)], d[std::size_t(x)]);
      if (!packets) hit[std::size_t(y) * W + x] = scene.intersect(o[std::size_t(x)], d[std::size_t(x)]).hit();
    }
    if (!packets) return;
    scene.intersect(o.data(), d.data(), o.size(), h.data());
    for (int x = 0; x < W; ++x) hit[std::size_t(y) * W + x] = h[std::size_t(x)].hit();
  });
  const double s = t0.seconds();
  *hits = 0;
  for (char c : hit) *hits += c;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);               // a line as each case ends, even into a file
  meshprep::log::set_level(meshprep::log::Level::Quiet);  // the rows only: no progress of each call
  const int width = argc > 1 ? std::atoi(argv[1]) : 2048;
  const BenchScene bs = build_bench_scene(width);
  const samples::SampleScene &dense = bs.dense, &low = bs.low;
  const Layout& layout = bs.layout;
  const std::vector<ProbeImage>& colors = bs.colors;
  const std::vector<Image>&probe_truth = bs.probe_truth, &view_refs = bs.view_refs;
  Camera cam;
  cam.width = width;
  std::printf("setup: %zu reference images of %d x %d in %.1f s\n", colors.size() + view_refs.size(), width, width / 2,
              bs.seconds);

  for (const auto* scene_mesh : {&dense, &low}) {
    const char* name = scene_mesh == &dense ? "dense" : "low";
    RendererOptions setup;
    setup.bake_res = width;
    const RenderOptions opt;
    const meshprep::Timer t_setup;
    const MultiProbeRenderer r(scene_mesh->mesh, layout, colors, {}, setup);
    const double setup_seconds = t_setup.seconds();
    std::printf("%s mesh: %zu faces, %zu probes, depth maps baked in %.2f s, probe memory %.0f MB\n", name,
                scene_mesh->mesh.face_count(), layout.probes.size(), setup_seconds, r.probe_memory_bytes() / 1e6);
    // Speed at a walk view, best of three.
    cam.position = layout.views[1];
    double single = 1e30, bare = 1e30, ours = 1e30;
    std::size_t hits = 0, px = std::size_t(cam.width) * cam.image_height();
    for (int i = 0; i < (std::getenv("PANOPREP_SPEED_ONLY") ? 20 : 3); ++i) {
      single = std::min(single, bare_rays_seconds(r.scene(), cam, false, &hits));
      bare = std::min(bare, bare_rays_seconds(r.scene(), cam, true, &hits));
      ours = std::min(ours, r.render(cam, opt).seconds_render);
    }
    std::printf("speed %-5s bare embree rays, single  %d x %d: %.3f s  %.2f Mrays/s (%.0f %% hit)\n", name, cam.width,
                cam.image_height(), single, px / single / 1e6, 100.0 * hits / px);
    std::printf("speed %-5s bare embree rays, packets %d x %d: %.3f s  %.2f Mrays/s\n", name, cam.width,
                cam.image_height(), bare, px / bare / 1e6);
    std::printf(
        "speed %-5s multiprobe depth, 9 probes %d x %d: %.3f s  %.2f Mpx/s  = %.0f %% of single rays, %.0f %% of "
        "packets\n",
        name, cam.width, cam.image_height(), ours, px / ours / 1e6, 100.0 * single / ours, 100.0 * bare / ours);
    if (std::getenv("PANOPREP_SPEED_ONLY")) continue;  // for profiling the pixel loop
    // Quality at the walk views.
    struct Variant {
      const char* label;
      RenderOptions o;
      const MultiProbeRenderer* renderer = nullptr;  ///< null: r
    };
    RenderOptions naive = opt, best = opt, blend = opt;
    naive.nearest_probe = true;
    blend.blend_k = 3;
    blend.agreement.agree = 0;  // the plain weights; the agreeing blend is measured in panoprep_bench_between
    RenderOptions bilinear = best;
    naive.filter = bilinear.filter = LookupFilter::Bilinear;
    std::vector<Variant> variants = {{"naive nearest visible probe", naive},
                                     {"scored best probe", best},
                                     {"scored blend of 3", blend},
                                     {"scored best probe, bilinear", bilinear}};
    static std::vector<std::string> labels;
    labels.reserve(64);
    std::unique_ptr<MultiProbeRenderer> ray_renderer;
    if (std::getenv("PANOPREP_RAY_VARIANTS")) {
      RendererOptions ray = setup;
      ray.visibility = Visibility::Ray;
      ray_renderer =
          std::make_unique<MultiProbeRenderer>(scene_mesh->mesh, layout, colors, std::vector<DepthMap>{}, ray);
      variants.push_back({"naive, ray visibility", naive, ray_renderer.get()});
      variants.push_back({"scored, ray visibility", best, ray_renderer.get()});
      RenderOptions bc = best;
      bc.score.closer = 0.0;
      variants.push_back({"scored, no closer gain", bc});
    }
    if (std::getenv("PANOPREP_SWEEP_WEIGHTS")) {
      for (double a : {0.1, 0.3, 0.6})
        for (double closer : {0.25, 0.5})
          for (double inc : {0.0, 0.5}) {
            RenderOptions o = opt;
            o.score.angle = a, o.score.closer = closer, o.score.incidence = inc;
            char b[64];
            std::snprintf(b, sizeof b, "angle %.1f closer %.2f inc %.1f", a, closer, inc);
            labels.push_back(b);
            variants.push_back({labels.back().c_str(), o});
          }
    }
    for (const Variant& v : variants) {
      double sum = 0;
      std::string per;
      for (std::size_t i = 0; i < layout.views.size(); ++i) {
        cam.position = layout.views[i];
        const Image img = (v.renderer ? *v.renderer : r).render(cam, v.o).image;
        const double q = hit_ws_psnr(img, view_refs[i]);
        sum += q;
        char b[32];
        std::snprintf(b, sizeof b, " %.2f", q);
        per += b;
      }
      double at_probe = 1e30;
      if (scene_mesh == &dense && !v.o.nearest_probe)
        for (std::size_t k = 0; k < layout.probes.size(); k += 2) {
          cam.position = layout.probes[k].position;
          at_probe = std::min(at_probe, hit_ws_psnr(r.render(cam, v.o).image, probe_truth[k]));
        }
      std::printf("quality %-5s %-28s mean WS-PSNR %.2f dB (views:%s)%s\n", name, v.label, sum / layout.views.size(),
                  per.c_str(),
                  at_probe < 1e29 ? (" at-probe worst " + std::to_string(at_probe).substr(0, 5) + " dB").c_str() : "");
    }
    // At the probes themselves (the exact geometry should give the image back).
    if (scene_mesh == &dense) {
      double worst = 1e30;
      for (std::size_t k = 0; k < layout.probes.size(); ++k) {
        cam.position = layout.probes[k].position;
        Image im(width, width / 2, 4);
        const RenderResult res = r.render(cam, opt);
        Image ref(width, width / 2, 4);
        for (int y = 0; y < ref.height; ++y)
          for (int x = 0; x < ref.width; ++x) {
            const glm::vec3 c = colors[k].sample(glm::vec3(latlong_direction(x + 0.5, y + 0.5, width, width / 2)));
            float* p = ref.at(x, y);
            p[0] = c.x, p[1] = c.y, p[2] = c.z, p[3] = 1;
          }
        worst = std::min(worst, hit_ws_psnr(res.image, ref));
      }
      std::printf("quality dense at-probe (exact geometry)        worst WS-PSNR %.2f dB over %zu probes\n", worst,
                  layout.probes.size());
    }
  }
  const double per_probe_8k = 8192.0 * 4096 * (3 * 2 * 4.0 / 3.0 + 4);
  std::printf("memory: a probe of 8192 x 4096 holds %.0f MB (half RGB with mips + f32 depth); 9 probes %.2f GB\n",
              per_probe_8k / 1e6, 9 * per_probe_8k / 1e9);
  return 0;
}
