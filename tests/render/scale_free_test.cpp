// The renderer judges a scene and its layout scaled together alike: the
// sample plaza at 1/1000 (a 5 cm model), at 100x (centimetres read as
// metres) and 1e6 m from the origin renders as at 1x from the same place,
// with the same probe images (docs/numerics.md states the tolerances).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "projector/evaluate/image_metrics.h"
#include "projector/render/materials.h"
#include "projector/render/reference.h"
#include "projector/render/renderer.h"
#include "samples/sample_scene.h"

using namespace projector;

namespace {

struct Placed {
  meshprep::Mesh mesh;
  Layout layout;
};

/// The scene and layout mapped by p -> s p + o.
Placed placed(const samples::SampleScene& sc, double s, const glm::dvec3& o) {
  Placed p{sc.mesh, sc.layout};
  auto map = [&](const glm::dvec3& v) { return s * v + o; };
  for (auto& v : p.mesh.positions) v = map(v);
  for (auto& pr : p.layout.probes) {
    pr.position = map(pr.position);
    for (auto& vol : pr.volumes) vol.min = map(vol.min), vol.max = map(vol.max);
  }
  for (auto& v : p.layout.views) v = map(v);
  for (auto& v : p.layout.walk_volumes) v.min = map(v.min), v.max = map(v.max);
  return p;
}

struct Renders {
  Image shaded;
  std::vector<std::int16_t> probe;
};

Renders render_at(const Placed& p, const std::vector<ProbeImage>& colors, const glm::dvec3& at,
                  const DepthBias& bias = {}) {
  // Depth maps as the renderer bakes them (lat-long f32), from the placed mesh.
  std::vector<DepthMap> depths;
  const RayScene scene(p.mesh);
  for (const Probe& pr : p.layout.probes) depths.push_back(bake_depth(scene, pr.position, DepthKind::LatLong, 1024));
  RendererOptions ro;
  ro.bias = bias;
  const MultiProbeRenderer renderer(p.mesh, p.layout, colors, depths, ro);
  Camera cam;
  cam.position = at;
  cam.width = 512;
  RenderOptions shaded, index;
  index.mode = ViewMode::ProbeIndex;
  return {renderer.render(cam, shaded).image, renderer.render(cam, index).probe};
}

}  // namespace

TEST(ScaleFree, TheSamplePlazaScaledOrFarFromTheOriginRendersAsAtOneX) {
  samples::SampleOptions so;
  so.detail = 0.02;
  const samples::SampleScene sc = samples::build_sample_scene(so);
  // The probes' images, once: a 360 image is a function of direction alone,
  // so it stands for the scaled scenes too.
  std::vector<ProbeImage> colors;
  {
    const RayScene scene(sc.mesh);
    const MaterialSampler mats(sc.mesh);
    ShadeOptions sh;
    sh.spp = 1;
    for (const Probe& p : sc.layout.probes) {
      Camera cam;
      cam.position = p.position;
      cam.width = 256;
      colors.emplace_back(render_shaded(scene, mats, cam, sh));
    }
  }
  const glm::dvec3 view = sc.layout.views[1];
  const Renders ref = render_at(placed(sc, 1.0, glm::dvec3(0.0)), colors, view);
  struct Case {
    const char* name;
    double s;
    glm::dvec3 o;
  };
  for (const Case& c : {Case{"1/1000", 1e-3, glm::dvec3(0.0)}, Case{"100x", 100.0, glm::dvec3(0.0)},
                        Case{"1e6 m away", 1.0, glm::dvec3(1e6, 0.0, -1e6)}}) {
    const Renders got = render_at(placed(sc, c.s, c.o), colors, c.s * view + c.o);
    std::size_t same = 0, hit = 0;
    for (std::size_t i = 0; i < ref.probe.size(); ++i) {
      if (ref.probe[i] < 0 && got.probe[i] < 0) continue;
      ++hit;
      same += ref.probe[i] == got.probe[i];
    }
    const double agree = double(same) / double(hit);
    const double psnr = ws_psnr(rgb_only(ref.shaded), rgb_only(got.shaded));
    // Stated in docs/numerics.md: the same probe at >= 99.5 % of the pixels,
    // the shaded render within 40 dB WS-PSNR of the 1x one.
    EXPECT_GE(agree, 0.995) << c.name;
    EXPECT_GE(psnr, 40.0) << c.name;
    std::printf("scale-free: %s: %.2f %% the same probe, %.1f dB\n", c.name, 100 * agree, psnr);
  }
  // What an absolute bias did: 1 cm at 1/1000 scale, where the probes stand
  // about 10 mm from what they see, is a bias of the whole distance. It lets
  // occluded probes through where the scene is thin: other probes win.
  DepthBias absolute;
  absolute.distance = 1.0f;
  const Renders old = render_at(placed(sc, 1e-3, glm::dvec3(0.0)), colors, 1e-3 * view, absolute);
  std::size_t same = 0, hit = 0;
  for (std::size_t i = 0; i < ref.probe.size(); ++i)
    if (ref.probe[i] >= 0 || old.probe[i] >= 0) ++hit, same += ref.probe[i] == old.probe[i];
  const double psnr_old = ws_psnr(rgb_only(ref.shaded), rgb_only(old.shaded));
  std::printf("scale-free: 1/1000 with a 1 cm bias: %.2f %% the same probe, %.1f dB\n", 100.0 * same / hit, psnr_old);
  EXPECT_LT(double(same) / double(hit), 0.995);  // the tolerance above catches it
  EXPECT_LT(psnr_old, 40.0);
}
