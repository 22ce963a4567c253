#include "bench/bench_scene.h"

#include "meshprep/util/timer.h"
#include "projector/evaluate/image_metrics.h"
#include "projector/raytrace/camera.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/materials.h"

using namespace projector;

BenchScene build_bench_scene(int width) {
  const meshprep::Timer t0;
  BenchScene s;
  s.dense = samples::build_sample_scene();
  samples::SampleOptions lo;
  lo.detail = 0.02;
  s.low = samples::build_sample_scene(lo);
  s.layout = s.dense.layout;
  for (const glm::dvec3 extra : {glm::dvec3(5, 1.7, -5), glm::dvec3(-5, 1.7, 10)}) {
    Probe p;
    p.name = "p" + std::to_string(s.layout.probes.size());
    p.position = extra;
    s.layout.probes.push_back(p);
  }
  const RayScene scene(s.dense.mesh);
  const MaterialSampler mats(s.dense.mesh);
  s.shade.spp = 2;
  Camera cam;
  cam.width = width;
  for (const Probe& p : s.layout.probes) {
    cam.position = p.position;
    s.probe_truth.push_back(render_shaded(scene, mats, cam, s.shade));
    s.colors.emplace_back(s.probe_truth.back());
  }
  for (const auto& v : s.layout.views) {
    cam.position = v;
    s.view_refs.push_back(render_shaded(scene, mats, cam, s.shade));
  }
  s.seconds = t0.seconds();
  return s;
}

double hit_ws_psnr(const Image& render, const Image& reference) {
  return ws_psnr(render, reference, coverage_mask(render));
}
