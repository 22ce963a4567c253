#include "bench/bench_scene.h"

#include "bench/file_scene.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "meshprep/io/mesh_io.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/image_metrics.h"
#include "projector/pipeline/prepare.h"
#include "projector/raytrace/camera.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/materials.h"

using namespace projector;

namespace {

/// The file scene (file_scene.h), its layout as given, and for the low-poly
/// mesh the file decimated with the layout to FACES (default 0.5 % of its
/// faces).
bool file_scene(BenchScene& s) {
  const std::optional<FileSceneSpec> spec = file_scene_spec();
  if (!spec) return false;
  s.dense = read_file_scene(*spec);
  s.layout = s.dense.layout;
  PrepareOptions o;
  o.faces = spec->faces > 0 ? spec->faces : std::max<std::size_t>(4, s.dense.mesh.face_count() / 200);
  s.low.mesh = prepare(s.dense.mesh, &s.layout, o).mesh;
  s.low.layout = s.layout;
  return true;
}

}  // namespace

BenchScene build_bench_scene(int width) {
  const meshprep::Timer t0;
  BenchScene s;
  if (!file_scene(s)) {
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
