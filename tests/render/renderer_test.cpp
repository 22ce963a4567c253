// The multiprobe renderer on analytic scenes with known answers.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <sstream>

#include "projector/evaluate/image_metrics.h"
#include "projector/raytrace/latlong.h"
#include "projector/render/renderer.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// An inward-facing box (a closed room) around `c`.
meshprep::Mesh room(const glm::dvec3& c, double h) {
  meshprep::Mesh m = testutil::make_cube(c - glm::dvec3(h), 2 * h);
  for (auto& f : m.faces) std::swap(f.y, f.z);
  return m;
}

/// A smooth, direction-dependent colour (the probe's "photograph").
glm::vec3 pattern(const glm::dvec3& d) {
  const double lon = std::atan2(d.x, -d.z), lat = std::asin(std::clamp(d.y, -1.0, 1.0));
  return glm::vec3(0.5 + 0.4 * std::sin(3 * lon) * std::cos(lat), 0.5 + 0.4 * std::sin(2 * lat),
                   0.5 + 0.3 * std::cos(lon));
}

Image pattern_image(int w) {
  Image im(w, w / 2, 3);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec3 c = pattern(latlong_direction(x + 0.5, y + 0.5, w, im.height));
      float* p = im.at(x, y);
      p[0] = c.x, p[1] = c.y, p[2] = c.z;
    }
  return im;
}

Image flat_image(int w, glm::vec3 c) {
  Image im(w, w / 2, 3);
  for (std::size_t i = 0; i < im.pixels.size(); i += 3)
    im.pixels[i] = c.x, im.pixels[i + 1] = c.y, im.pixels[i + 2] = c.z;
  return im;
}

/// WS-PSNR of the hit pixels of `a` against `b`.
double hit_ws_psnr(const Image& a, const Image& b) { return projector::ws_psnr(a, b, coverage_mask(a)); }

}  // namespace

TEST(Renderer, ProbeInsideATexturedBoxRendersItsImageBack) {
  const glm::dvec3 c(1.0, 1.7, -2.0);
  const meshprep::Mesh m = room(c, 3.0);
  const Layout l = testutil::layout_of({c});
  const Image img = pattern_image(256);
  for (Visibility vis : {Visibility::Depth, Visibility::Ray}) {
    RendererOptions o;
    o.visibility = vis;
    o.bake_res = 512;
    const MultiProbeRenderer r(m, l, {ProbeImage(img)}, {}, o);
    Camera cam;
    cam.position = c;
    cam.width = 256;
    const RenderResult res = r.render(cam);
    EXPECT_EQ(res.hit_pixels, res.pixels);
    EXPECT_EQ(res.fallback_fraction, 0.0);
    EXPECT_GE(hit_ws_psnr(res.image, img), 40.0);
    // No cracks at the seam (first and last columns) or the poles (rows 0, H-1).
    for (int y : {0, 1, 64, 126, 127})
      for (int x : {0, 1, 128, 254, 255}) {
        const float* p = res.image.at(x, y);
        const float* q = img.at(x, y);
        ASSERT_EQ(p[3], 1.0f) << x << "," << y;
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(p[k], q[k], 0.02) << x << "," << y;
      }
  }
}

TEST(Renderer, SeamLookupInterpolatesAcrossTheEdge) {
  Image im(8, 4, 3, 0.0f);
  for (int y = 0; y < 4; ++y) im.at(0, y)[0] = 1.0f;  // first column red, last black
  const ProbeImage p(im);
  // +Z is exactly the seam: halfway between the last and the first column.
  EXPECT_NEAR(p.sample({0, 0, 1}).x, 0.5f, 1e-3f);
  EXPECT_NEAR(p.sample(glm::normalize(glm::vec3(1e-4f, 0, 1))).x, 0.5f, 0.01f);
  // The poles are finite and clamp to the top and bottom rows.
  EXPECT_TRUE(std::isfinite(p.sample({0, 1, 0}).x));
  EXPECT_TRUE(std::isfinite(p.sample({0, -1, 0}).y));
}

namespace {
/// Ground and a 3 m wall at x = 0; probe A left of it, probe B right.
meshprep::Mesh divided_plaza() {
  meshprep::Mesh g = testutil::make_grid(20, 20.0);
  for (auto& p : g.positions) p -= glm::dvec3(10.0, 0.0, 10.0);
  // A unit cube scaled to 0.2 x 3 x 20 m, then moved to straddle x = 0.
  g.append(testutil::make_cube(glm::dvec3(0.0), 1.0),
           glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(-0.1, 0.0, -10.0)), glm::dvec3(0.2, 3.0, 20.0)), 1000);
  return g;
}
}  // namespace

TEST(Renderer, APointSeenByOneProbeOnlyTakesItsColour) {
  const meshprep::Mesh m = divided_plaza();
  const Layout l = testutil::layout_of({{-3, 1.7, 0}, {3, 1.7, 0}});
  const std::vector<ProbeImage> colors = {ProbeImage(flat_image(64, {1, 0, 0})), ProbeImage(flat_image(64, {0, 0, 1}))};
  for (Visibility vis : {Visibility::Depth, Visibility::Ray})
    for (DepthEncoding enc : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16, DepthEncoding::Rgba8}) {
      if (vis == Visibility::Ray && enc != DepthEncoding::F32) continue;
      RendererOptions o;
      o.visibility = vis;
      o.bake_encoding = enc;
      o.bake_res = 1024;
      const MultiProbeRenderer r(m, l, colors, {}, o);
      Camera cam;
      cam.position = {-2, 1.6, -1};
      cam.width = 256;
      const RenderResult res = r.render(cam);
      int left = 0, wrong = 0;
      for (int y = 0; y < res.image.height; ++y)
        for (int x = 0; x < res.image.width; ++x) {
          glm::dvec3 o3, d;
          cam.ray(x + 0.5, y + 0.5, o3, d);
          const Hit h = r.scene().intersect(o3, d);
          if (!h.hit()) continue;
          const glm::dvec3 p = o3 + d * double(h.t);
          if (p.x > -0.15) continue;  // the left half, wall included
          ++left;
          const float* px = res.image.at(x, y);
          if (res.probe[std::size_t(y) * res.image.width + x] == 1 || px[2] > 0.01f) ++wrong;
        }
      EXPECT_GT(left, 1000);
      EXPECT_EQ(wrong, 0) << "visibility " << (vis == Visibility::Ray ? "ray" : "depth") << " " << to_string(enc);
    }
}

TEST(Renderer, FastPathChoosesWhatTheGeneralPathChooses) {
  // Shaded best-probe renders take a fast path; the debug modes take the
  // general one. Both must pick the same probe and fallback at every pixel,
  // with probes that are occluded, behind the wall and at grazing angles.
  const meshprep::Mesh m = divided_plaza();
  Layout l = testutil::layout_of({{-3, 1.7, 0}, {3, 1.7, 0}, {-6, 0.5, 6}, {0.5, 4.0, -8}});
  l.probes[2].weight = 2.0;
  l.probes[1].weight = 50.0;  // the best cost almost everywhere, occluded behind the wall from the left
  std::vector<ProbeImage> colors;
  for (int k = 0; k < 4; ++k) colors.emplace_back(pattern_image(128));
  RendererOptions setup;
  setup.bake_res = 256;
  const MultiProbeRenderer r(m, l, colors, {}, setup);
  const RenderOptions o;
  for (const glm::dvec3 at : {glm::dvec3(-2, 1.6, -1), glm::dvec3(-5, 0.3, 3.0)}) {  // left of the wall
    Camera cam;
    cam.position = at;
    cam.width = 256;
    RenderOptions shaded = o, index = o;
    index.mode = ViewMode::ProbeIndex;
    const RenderResult a = r.render(cam, shaded), b = r.render(cam, index);
    int differ = 0, chosen = 0;
    for (std::size_t i = 0; i < a.probe.size(); ++i) {
      differ += a.probe[i] != b.probe[i] || a.fallback[i] != b.fallback[i];
      chosen += a.probe[i] >= 0;
    }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(chosen, 10000);
    // The wall hides probe 1 from the left: the others take over there.
    EXPECT_GT(a.probe_pixels[0] + a.probe_pixels[2] + a.probe_pixels[3], 1000);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a.probe_pixels[k], b.probe_pixels[k]) << k;
  }
}

TEST(Renderer, EachFallbackFiresWhereExpected) {
  // The viewer stands in a closed room no probe is in: nothing is visible.
  const glm::dvec3 c(0, 1.5, 0);
  meshprep::Mesh m = room(c, 2.0);
  const Layout base = testutil::layout_of({{10, 1.7, 0}, {-10, 1.7, 0}});
  const std::vector<ProbeImage> colors = {ProbeImage(flat_image(32, {1, 0, 0})), ProbeImage(flat_image(32, {0, 1, 0}))};
  Camera cam;
  cam.position = c;
  cam.width = 64;
  auto fallbacks_of = [&](const meshprep::Mesh& mesh, const Layout& l) {
    RendererOptions o;
    o.visibility = Visibility::Ray;
    const MultiProbeRenderer r(mesh, l, colors, {}, o);
    return r.render(cam);
  };
  auto all_are = [](const RenderResult& res, Fallback f) {
    for (auto x : res.fallback)
      if (x != f) return false;
    return true;
  };
  Layout with_global = base;
  with_global.global_probe = "p1";
  RenderResult res = fallbacks_of(m, with_global);
  EXPECT_TRUE(all_are(res, Fallback::GlobalProbe));
  EXPECT_NEAR(res.image.at(5, 20)[1], 1.0f, 1e-3f);  // the global probe's green
  EXPECT_DOUBLE_EQ(res.fallback_fraction, 1.0);

  m.colors.assign(m.vertex_count(), glm::vec4(0.2f, 0.3f, 0.4f, 1.0f));  // alpha 1: a flat colour
  res = fallbacks_of(m, base);
  EXPECT_TRUE(all_are(res, Fallback::VertexColor));
  EXPECT_NEAR(res.image.at(10, 10)[2], 0.4f, 1e-5f);

  m.colors.assign(m.vertex_count(), glm::vec4(0.2f, 0.3f, 0.4f, 1.0f / 255.0f));  // alpha 1/255: probe 0
  res = fallbacks_of(m, base);
  EXPECT_TRUE(all_are(res, Fallback::VertexProbe));
  EXPECT_NEAR(res.image.at(10, 10)[0], 1.0f, 1e-3f);

  m.colors.clear();
  Layout flat = base;
  flat.fallback_color = glm::dvec3(0.25, 0.5, 0.75);
  res = fallbacks_of(m, flat);
  EXPECT_TRUE(all_are(res, Fallback::FlatColor));
  EXPECT_NEAR(res.image.at(3, 3)[0], 0.25f, 1e-6f);
  EXPECT_NEAR(res.image.at(3, 3)[2], 0.75f, 1e-6f);
}

TEST(Renderer, ExcludedProbesAreNotUsed) {
  const glm::dvec3 c(0, 1.5, 0);
  const meshprep::Mesh m = room(c, 3.0);
  const Layout l = testutil::layout_of({c + glm::dvec3(0.5, 0, 0), c - glm::dvec3(0.5, 0, 0)});
  const std::vector<ProbeImage> colors = {ProbeImage(flat_image(32, {1, 0, 0})), ProbeImage(flat_image(32, {0, 1, 0}))};
  RendererOptions o;
  o.visibility = Visibility::Ray;
  o.exclude = {"p0"};
  const MultiProbeRenderer r(m, l, colors, {}, o);
  Camera cam;
  cam.position = c;
  cam.width = 64;
  const RenderResult res = r.render(cam);
  EXPECT_EQ(res.probe_pixels[0], 0u);
  EXPECT_EQ(res.probe_pixels[1], res.hit_pixels);
  // Left out of one render only, p1 leaves the pixels to p0's... which the
  // renderer never loaded: every hit pixel falls back.
  RenderOptions without_p1;
  without_p1.leave_out = {"p1"};
  const RenderResult none = r.render(cam, without_p1);
  EXPECT_EQ(none.probe_pixels[0] + none.probe_pixels[1], 0u);
  EXPECT_GT(none.hit_pixels, 0u);
  EXPECT_DOUBLE_EQ(none.fallback_fraction, 1.0);
  RenderOptions unknown;
  unknown.leave_out = {"nobody"};
  EXPECT_THROW(r.render(cam, unknown), std::invalid_argument);
  std::ostringstream so, sr, sw;
  so << o;
  sr << res;
  sw << without_p1;
  EXPECT_EQ(so.str().rfind("RendererOptions[ray visibility, DepthBias[", 0), 0u) << so.str();
  EXPECT_NE(so.str().find(", without p0, baked "), std::string::npos) << so.str();
  EXPECT_EQ(
      sw.str(), "RenderOptions[shaded, 1 x 1 spp, the best probe, footprint lookups, score weights (angle " + [] {
        std::ostringstream w;
        const ScoreWeights d;
        w << d.angle << ", resolution " << d.resolution << ", closer " << d.closer << ", incidence " << d.incidence
          << ", outside volume " << d.outside_volume << ", other surface " << d.other_surface << " beyond "
          << d.other_surface_tolerance;
        return w.str();
      }() + "), leaving out p1]");
  const std::string hit = std::to_string(res.hit_pixels) + " of " + std::to_string(res.pixels) + " pixels hit";
  EXPECT_NE(sr.str().find(hit), std::string::npos) << sr.str();
  EXPECT_NE(sr.str().find("probes' pixels 0 " + std::to_string(res.hit_pixels) + ", "), std::string::npos) << sr.str();
}

TEST(Renderer, PinholeAndEquirectAgreeWhereTheyOverlap) {
  const glm::dvec3 c(0.3, 1.7, -0.2);
  const meshprep::Mesh m = room(glm::dvec3(0, 1.5, 0), 4.0);
  const Layout l = testutil::layout_of({c});
  const Image img = pattern_image(512);
  RendererOptions setup;
  setup.visibility = Visibility::Ray;
  const MultiProbeRenderer r(m, l, {ProbeImage(img)}, {}, setup);
  const RenderOptions o;
  Camera eq;
  eq.position = c + glm::dvec3(0.4, -0.1, 0.3);  // off the probe: a real projection
  eq.width = 1024;
  const RenderResult e = r.render(eq, o);
  for (double yaw : {0.0, 100.0, 180.0}) {
    Camera ph = eq;
    ph.type = Camera::Type::Pinhole;
    ph.width = 160;
    ph.height = 120;
    ph.vfov_deg = 70;
    ph.yaw_deg = yaw;
    ph.pitch_deg = 20;
    const RenderResult p = r.render(ph, o);
    double err = 0;
    for (int y = 0; y < ph.height; ++y)
      for (int x = 0; x < ph.width; ++x) {
        glm::dvec3 o3, d;
        ph.ray(x + 0.5, y + 0.5, o3, d);
        const glm::dvec2 xy = latlong_coords(d, eq.width, eq.width / 2);
        const int ex = std::min(int(xy.x), eq.width - 1), ey = std::min(int(xy.y), eq.width / 2 - 1);
        for (int k = 0; k < 3; ++k) err += std::abs(p.image.at(x, y)[k] - e.image.at(ex, ey)[k]);
      }
    EXPECT_LT(err / (3.0 * ph.width * ph.height), 0.01) << "yaw " << yaw;
  }
}

TEST(Renderer, OutputDoesNotDependOnTheThreadCount) {
  const meshprep::Mesh m = divided_plaza();
  const Layout l = testutil::layout_of({{-3, 1.7, 0}, {3, 1.7, 2}});
  const std::vector<ProbeImage> colors = {ProbeImage(pattern_image(128)), ProbeImage(pattern_image(128))};
  RendererOptions setup;
  setup.bake_res = 256;
  const MultiProbeRenderer r(m, l, colors, {}, setup);
  RenderOptions o;
  o.spp = 2;
  o.blend_k = 2;
  Camera cam;
  cam.position = {0.5, 1.6, 3};
  cam.width = 128;
  const RenderResult a = r.render(cam, o);
  RenderResult b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = r.render(cam, o);
  }
  EXPECT_EQ(a.image.pixels, b.image.pixels);
  EXPECT_EQ(a.probe, b.probe);
}

TEST(Renderer, StereoPairIsOverUnderWithEyesApart) {
  Camera cam;
  cam.width = 64;
  cam.ipd = 0.064;
  EXPECT_EQ(cam.image_height(), 64);
  glm::dvec3 ol, or_, d;
  cam.ray(16.5, 10.5, ol, d);
  cam.ray(16.5, 42.5, or_, d);
  EXPECT_NEAR(glm::length(ol - or_), 0.064, 1e-9);
}

#include "projector/pipeline/fallback_authoring.h"

TEST(FallbackAuthoring, UnseenFacesGetTheDenseColourSeenOnesTheirProbe) {
  // A closed box standing on a floor; one probe outside it (+X side).
  meshprep::Mesh floor_ = testutil::make_grid(4, 8.0);
  for (auto& p : floor_.positions) p -= glm::dvec3(4.0, 0.0, 4.0);
  meshprep::Mesh simple = floor_;
  simple.append(testutil::make_cube(glm::dvec3(-0.5, 0.0, -0.5), 1.0), glm::dmat4(1.0), 100);
  // The dense mesh: the same shapes, coloured red.
  meshprep::Mesh dense = simple;
  dense.colors.assign(dense.vertex_count(), glm::vec4(0.8f, 0.1f, 0.1f, 1.0f));
  const Layout l =
      testutil::layout_of({{3, 1.5, 0}, {-30, -5, 0}});  // the second probe is under the floor: sees nothing on top
  const FallbackAuthoringResult r = author_fallbacks(simple, dense, l);
  ASSERT_EQ(r.mesh.face_count(), simple.face_count());
  ASSERT_EQ(r.mesh.colors.size(), 3 * simple.face_count());
  EXPECT_GT(r.unseen_faces, 0u);  // the cube's bottom and -X side
  EXPECT_EQ(r.colored_from_dense, simple.face_count());
  int seen_by_0 = 0, unseen = 0;
  for (std::size_t f = 0; f < r.mesh.face_count(); ++f) {
    const glm::vec4 c = r.mesh.colors[r.mesh.faces[f].x];
    EXPECT_NEAR(c.r, 0.8f, 1e-4f);
    if (std::abs(c.a - 1.0f / 255.0f) < 1e-6f) ++seen_by_0;
    if (c.a == 1.0f) ++unseen;
  }
  EXPECT_GT(seen_by_0, 0);
  EXPECT_EQ(static_cast<std::size_t>(unseen), r.unseen_faces);
  // The cube's +X side (faces 10, 11 of make_cube, after the floor's 32) sees probe 0.
  EXPECT_NEAR(r.mesh.colors[r.mesh.faces[32 + 10].x].a, 1.0f / 255.0f, 1e-6f);
  // Its -X side faces away from the probe and down at the other: unseen, flat.
  EXPECT_EQ(r.mesh.colors[r.mesh.faces[32 + 8].x].a, 1.0f);
}

TEST(Renderer, AnAgreeingBlendDropsTheGhostOfAProbeThatSeesSomethingElse) {
  // Probe A (near the camera) and probe B both see the divided plaza's left
  // half; B's image holds a dark band (a thing the mesh lacks, in front of
  // the surface) across its whole lower half. A plain blend of two mixes
  // the band in; an agreeing blend gives A's colour wherever A is the best.
  const meshprep::Mesh m = divided_plaza();
  const Layout l = testutil::layout_of({{-2.5, 1.7, -1.5}, {-6, 1.7, 3}});
  Image ghost = flat_image(128, {0.5f, 0.5f, 0.5f});
  for (int y = ghost.height / 2; y < ghost.height; ++y)
    for (int x = 0; x < ghost.width; ++x) std::fill(ghost.at(x, y), ghost.at(x, y) + 3, 0.05f);
  const std::vector<ProbeImage> colors = {ProbeImage(flat_image(128, {0.5f, 0.5f, 0.5f})), ProbeImage(ghost)};
  RendererOptions setup;
  setup.bake_res = 512;
  const MultiProbeRenderer r(m, l, colors, {}, setup);
  Camera cam;
  cam.position = {-2, 1.6, -1};
  cam.width = 128;
  RenderOptions plain, agreeing;
  plain.blend_k = agreeing.blend_k = 2;
  plain.agreement.agree = 0;
  const RenderResult a = r.render(cam, plain), b = r.render(cam, agreeing);
  // Where the plain blend is darkened by a third or more, B's lookup is deep
  // in the band; along the band's edge B's lookups hold detail, which
  // widens the tolerance, so there the band counts in part.
  int a_won = 0, ghosted = 0, kept = 0, dropped = 0;
  double dark_plain = 0, dark_agreeing = 0;
  for (std::size_t i = 0; i < b.probe.size(); ++i) {
    if (b.probe[i] != 0 || b.fallback[i] != Fallback::None) continue;
    ++a_won;
    kept += std::abs(a.image.pixels[i * 4] - 0.5f) < 1e-3f;
    if (a.image.pixels[i * 4] > 0.35f) continue;
    ++ghosted;
    dropped += std::abs(b.image.pixels[i * 4] - 0.5f) < 1e-3f;
    dark_plain += 0.5f - a.image.pixels[i * 4];
    dark_agreeing += 0.5f - b.image.pixels[i * 4];
  }
  EXPECT_GT(a_won, 1000);
  EXPECT_GT(ghosted, a_won / 10) << "the plain blend shows B's band where A is best";
  EXPECT_GE(dropped, 0.75 * ghosted);
  EXPECT_LT(dark_agreeing, 0.1 * dark_plain);
  EXPECT_GT(kept, 100) << "where B sees the surface the plain blend is A's colour too";
}

TEST(Renderer, AProbeWhoseSceneDepthShowsAnotherSurfaceGivesWayToOneThatSeesThePoint) {
  // The low-poly mesh is the ground; the dense scene has a low wall too,
  // which hides a patch of ground from probe A (its image shows the wall
  // there) but not from probe B. With the dense scene's depth as A's and
  // B's scene depth, that patch takes B; elsewhere the choice is unchanged.
  meshprep::Mesh ground = testutil::make_grid(20, 20.0);
  for (auto& p : ground.positions) p -= glm::dvec3(10.0, 0.0, 10.0);
  meshprep::Mesh dense = ground;
  dense.append(testutil::make_cube(glm::dvec3(0.0), 1.0),
               glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(-2.05, 0.0, -1.0)), glm::dvec3(0.1, 1.2, 2.0)),
               1000);
  const Layout l = testutil::layout_of({{-3, 1.7, 0}, {3, 1.7, 0}});
  const std::vector<ProbeImage> colors = {ProbeImage(flat_image(128, {1, 0, 0})),
                                          ProbeImage(flat_image(128, {0, 0, 1}))};
  const RayScene dense_scene(dense);
  std::vector<DepthMap> scene_depths;
  for (const Probe& p : l.probes) scene_depths.push_back(bake_depth(dense_scene, p.position, DepthKind::LatLong, 1024));
  RendererOptions setup;
  setup.bake_res = 1024;
  const MultiProbeRenderer plain(ground, l, colors, {}, setup), informed(ground, l, colors, {}, setup, scene_depths);
  Camera cam;
  cam.position = {-1, 1.6, 3};
  cam.width = 256;
  RenderOptions strict;
  strict.score.other_surface = 1e3;  // any probe that sees the point beats one that shows the wall
  const RenderResult a = plain.render(cam), b = informed.render(cam, strict), c = informed.render(cam);
  auto hidden_from = [&](const glm::dvec3& probe, const glm::dvec3& p) {
    const glm::dvec3 d = p - probe;
    return dense_scene.occluded(probe, glm::normalize(d), 0.0f, float(glm::length(d)) - 1e-3f);
  };
  int behind_wall = 0, took_a_unaware = 0, took_b = 0, took_b_by_default = 0, elsewhere = 0, unchanged = 0;
  for (int y = 0; y < cam.image_height(); ++y)
    for (int x = 0; x < cam.width; ++x) {
      const std::size_t i = std::size_t(y) * cam.width + x;
      glm::dvec3 o, d;
      cam.ray(x + 0.5, y + 0.5, o, d);
      const Hit h = plain.scene().intersect(o, d);
      if (!h.hit()) continue;
      const glm::dvec3 p = o + d * double(h.t);
      const bool from_a = hidden_from(l.probes[0].position, p), from_b = hidden_from(l.probes[1].position, p);
      if (from_a && !from_b) {
        ++behind_wall;
        took_a_unaware += a.probe[i] == 0;
        took_b += b.probe[i] == 1;
        took_b_by_default += c.probe[i] == 1;
      } else if (!from_a && !from_b) {
        ++elsewhere;
        unchanged += b.probe[i] == a.probe[i];
      }
    }
  EXPECT_GT(behind_wall, 200);
  EXPECT_GT(took_a_unaware, behind_wall / 2) << "without scene depth A (nearer) takes the patch it cannot see";
  EXPECT_GE(took_b, behind_wall - behind_wall / 50)
      << "at most 2 % along the wall's shadow edge, where texels straddle it";
  EXPECT_GT(took_b_by_default, behind_wall / 2) << "the default cost (1) is enough where A and B are alike";
  EXPECT_GE(unchanged, elsewhere - elsewhere / 50);
}
