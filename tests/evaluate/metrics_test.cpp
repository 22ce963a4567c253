// Silhouette and image metrics with answers known by hand.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "projector/evaluate/image_metrics.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/raytrace/latlong.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

meshprep::Mesh uv_sphere(const glm::dvec3& c, double r, int nu = 384, int nv = 192) {
  meshprep::Mesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      m.positions.push_back(c + r * glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const unsigned a = j * (nu + 1) + i, b = a + 1, cc = a + nu + 2, d = a + nu + 1;
      if (j > 0) m.faces.emplace_back(a, b, cc);
      if (j < nv - 1) m.faces.emplace_back(a, cc, d);
    }
  m.face_source.resize(m.faces.size());
  return m;
}

/// A rectangle in the plane z = -d, [x0, x1] x [y0, y1], facing +Z.
meshprep::Mesh rect(double x0, double x1, double y0, double y1, double d) {
  meshprep::Mesh m;
  m.positions = {{x0, y0, -d}, {x1, y0, -d}, {x1, y1, -d}, {x0, y1, -d}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  m.face_source = {0, 1};
  return m;
}

/// Solid angle of the rectangle [x0,x1] x [y0,y1] at distance d on the axis
/// (exact: the difference form of 4 arctan(xy / (d sqrt(d^2 + x^2 + y^2)))).
double rect_solid_angle(double x0, double x1, double y0, double y1, double d) {
  auto F = [d](double x, double y) { return std::atan2(x * y, d * std::sqrt(d * d + x * x + y * y)); };
  return F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0);
}

meshprep::Mesh room(const glm::dvec3& c, double h) {
  meshprep::Mesh m = testutil::make_cube(c - glm::dvec3(h), 2 * h);
  for (auto& f : m.faces) std::swap(f.y, f.z);
  return m;
}

}  // namespace

TEST(Silhouette, AMeshAgainstItselfHasNoError) {
  const meshprep::Mesh m = uv_sphere({0, 1.5, -6}, 1.0);
  const RayScene s(m);
  SilhouetteOptions o;
  const DepthView v = render_depth_view(s, {0, 1.5, 0}, 512);
  const ViewpointSilhouette r = compare_depth_views(v, v, o);
  EXPECT_EQ(r.coverage_error, 0.0);
  EXPECT_EQ(r.wrong_surface, 0.0);
  EXPECT_EQ(r.contour_chamfer_deg, 0.0);
}

TEST(Silhouette, ConcentricContoursGiveTheAngleBetweenThem) {
  // Two spheres on one centre: their contours are concentric circles of
  // angular radius asin(R/D); every point of one is that far from the other.
  const double D = 8.0, R1 = 1.0, R2 = 1.5;
  const glm::dvec3 eye(0, 1.5, 0), c = eye + glm::dvec3(0, 0, -D);
  const RayScene a(uv_sphere(c, R1)), b(uv_sphere(c, R2));
  const int W = 2048;
  const double expected = (std::asin(R2 / D) - std::asin(R1 / D)) * 180 / M_PI;
  const double pixel = 360.0 / W;
  const ViewpointSilhouette r = compare_depth_views(render_depth_view(a, eye, W), render_depth_view(b, eye, W), {});
  EXPECT_NEAR(r.contour_chamfer_deg, expected, pixel) << "expected " << expected;
  // And a sphere turned about the viewer by a known angle moves its contour
  // by at most that angle (half of it on average is a loose lower bound).
  const double turn = 2.0 * M_PI / 180;
  const glm::dvec3 c2 = eye + D * glm::dvec3(std::sin(turn), 0, -std::cos(turn));
  const RayScene b2(uv_sphere(c2, R1));
  const ViewpointSilhouette t = compare_depth_views(render_depth_view(a, eye, W), render_depth_view(b2, eye, W), {});
  EXPECT_LT(t.contour_chamfer_deg, 2.0 + pixel);
  EXPECT_GT(t.contour_chamfer_deg, 0.5);
}

TEST(Silhouette, FarApartContoursGiveTheAngleBetweenThem) {
  // A small sphere, and in the other mesh the same sphere turned 60 deg
  // about the viewer: every contour pixel's nearest pixel of the other
  // contour is tens of degrees away, where the nearest-point search looks
  // at every point instead of shells of cells. From a point of one circle
  // (angular radius rho) the other circle is between theta - 2 rho and
  // theta away, theta - rho on average.
  const double D = 8.0, R = 0.5, theta = 60.0 * M_PI / 180;
  const glm::dvec3 eye(0, 1.5, 0);
  const RayScene a(uv_sphere(eye + glm::dvec3(0, 0, -D), R));
  const RayScene b(uv_sphere(eye + D * glm::dvec3(std::sin(theta), 0, -std::cos(theta)), R));
  const int W = 1024;
  const double rho = std::asin(R / D) * 180 / M_PI, pixel = 360.0 / W;
  const ViewpointSilhouette r = compare_depth_views(render_depth_view(a, eye, W), render_depth_view(b, eye, W), {});
  EXPECT_NEAR(r.contour_chamfer_deg, 60.0 - rho, 0.25 * rho + pixel) << "rho " << rho;
}

TEST(Silhouette, AHoleInAWallGivesItsSolidAngleAsCoverageError) {
  const double d = 4.0;
  const meshprep::Mesh wall = rect(-3, 3, -2, 2, d);
  // The same wall with a 1 m x 0.6 m hole at (0.5 .. 1.5, -0.2 .. 0.4).
  meshprep::Mesh holed = rect(-3, 0.5, -2, 2, d);
  holed.append(rect(1.5, 3, -2, 2, d), glm::dmat4(1.0), 2);
  holed.append(rect(0.5, 1.5, -2, -0.2, d), glm::dmat4(1.0), 4);
  holed.append(rect(0.5, 1.5, 0.4, 2, d), glm::dmat4(1.0), 6);
  const double expected = rect_solid_angle(0.5, 1.5, -0.2, 0.4, d) / rect_solid_angle(-3, 3, -2, 2, d);
  const RayScene a(wall), b(holed);
  const ViewpointSilhouette r =
      compare_depth_views(render_depth_view(a, glm::dvec3(0.0), 2048), render_depth_view(b, glm::dvec3(0.0), 2048), {});
  EXPECT_NEAR(r.coverage_error, expected, 0.02 * expected) << "expected " << expected;
  EXPECT_EQ(r.wrong_surface, 0.0);
}

TEST(Silhouette, WrongSurfaceCountsDepthsOffByMoreThanTwoPercent) {
  // The same angular extent at 4.0 m, 4.2 m (5 % off) and 4.04 m (1 % off).
  const RayScene a(rect(-3, 3, -2, 2, 4.0)), b(rect(-3.15, 3.15, -2.1, 2.1, 4.2)),
      c(rect(-3.03, 3.03, -2.02, 2.02, 4.04));
  const DepthView va = render_depth_view(a, glm::dvec3(0.0), 512);
  EXPECT_NEAR(compare_depth_views(va, render_depth_view(b, glm::dvec3(0.0), 512), {}).wrong_surface, 1.0, 0.01);
  EXPECT_EQ(compare_depth_views(va, render_depth_view(c, glm::dvec3(0.0), 512), {}).wrong_surface, 0.0);
}

TEST(Silhouette, NoFalseContoursAtTheSeamThePolesOrOnGrazingGround) {
  // Inside a closed room: every direction hits, nothing occludes anything.
  const RayScene r(room({0.2, 1.0, -0.3}, 3.0));
  const DepthView v = render_depth_view(r, {0, 1.2, 0}, 1024);
  int n = 0;
  for (char c : contour_pixels(v)) n += c;
  EXPECT_EQ(n, 0);
  // A huge ground plane seen from eye height: its far edge is a contour,
  // the grazing ground itself is not.
  meshprep::Mesh g = testutil::make_grid(64, 2000.0);
  for (auto& p : g.positions) p -= glm::dvec3(1000.0, 0.0, 1000.0);
  const DepthView gv = render_depth_view(RayScene(g), {0, 1.7, 0}, 1024);
  const std::vector<char> c = contour_pixels(gv);
  for (int y = 0; y < gv.height; ++y)
    for (int x = 0; x < gv.width; ++x)
      if (c[std::size_t(y) * gv.width + x]) {
        ASSERT_LE(std::abs(y - gv.height / 2), 2) << "false contour at row " << y;
      }
}

TEST(ImageMetrics, WsPsnrMatchesAHandComputation) {
  // 4 x 2: the top row errs by 0.1 in red, the bottom by 0.2 in green.
  Image a(4, 2, 3, 0.5f), b(4, 2, 3, 0.5f);
  for (int x = 0; x < 4; ++x) b.at(x, 0)[0] = 0.6f, b.at(x, 1)[1] = 0.3f;
  // Row weights cos((j + 0.5 - 1) * pi / 2): both cos(pi/4).
  const double w = std::cos(M_PI / 4);
  const double mse = (4 * w * 0.01 + 4 * w * 0.04) / (3 * 8 * w);
  EXPECT_NEAR(ws_psnr(a, b), 10 * std::log10(1 / mse), 1e-4);
  EXPECT_TRUE(std::isinf(ws_psnr(a, a)));
  // Values are clamped to [0, 1] first.
  Image c = a;
  c.at(0, 0)[2] = 7.0f;
  Image d = a;
  d.at(0, 0)[2] = 1.0f;
  Image e = a;
  e.at(0, 0)[2] = 1.0f;  // 7 clamps to 1: c and e agree there
  EXPECT_TRUE(std::isinf(ws_psnr(c, e)));
  EXPECT_NEAR(ws_psnr(c, a), ws_psnr(d, a), 1e-9);
}

TEST(ImageMetrics, SsimMatchesAHandComputation) {
  // Constant images: variances and covariance vanish, so
  // SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1) on sRGB luminance.
  Image a(32, 16, 3, 0.5f), b(32, 16, 3, 0.2f);
  const double la = linear_to_srgb(0.5f), lb = linear_to_srgb(0.2f), C1 = 1e-4;
  EXPECT_NEAR(ssim(a, b).mean, (2 * la * lb + C1) / (la * la + lb * lb + C1), 1e-5);
  EXPECT_NEAR(ssim(a, a).mean, 1.0, 1e-9);
  // A noisy image against itself is 1, against its negative is low.
  Image n(64, 32, 3);
  for (std::size_t i = 0; i < n.pixels.size(); ++i) n.pixels[i] = float((i * 2654435761u >> 7) % 1000) / 1000.0f;
  Image inv = n;
  for (float& v : inv.pixels) v = 1.0f - v;
  EXPECT_NEAR(ssim(n, n).mean, 1.0, 1e-9);
  EXPECT_LT(ssim(n, inv).mean, 0.2);
}

TEST(Score, AtProbeAgainstAConstantImageIsExactAndReportsRenders) {
  testutil::ScratchDir dir;
  const glm::dvec3 c(0, 1.5, 0);
  const meshprep::Mesh m = room(c, 3.0);
  Layout l;
  for (int i = 0; i < 2; ++i) {
    Probe p;
    p.name = "p" + std::to_string(i);
    p.position = c + glm::dvec3(0.5 * i, 0, 0);
    p.color = dir.path(p.name + ".exr");
    Image im(128, 64, 3, i == 0 ? 0.25f : 0.5f);  // exactly representable in half floats
    write_image(p.color, im);
    l.probes.push_back(p);
  }
  ScoreOptions o;
  o.renderer.visibility = Visibility::Ray;
  o.images_dir = dir.path("renders");
  const ScoreReport r = score(m, dir.path("layout.json"), l, o);
  ASSERT_EQ(r.probes.size(), 2u);
  EXPECT_TRUE(std::isinf(r.probes[0].ws_psnr_db));
  std::ostringstream printed, opts;
  printed << r;
  EXPECT_EQ(printed.str().rfind("ScoreReport[2 probes, mean: WS-PSNR ", 0), 0u) << printed.str();
  opts << o;
  EXPECT_EQ(
      opts.str().rfind("ScoreOptions[every probe, images in " + o.images_dir + ", RendererOptions[ray visibility, ", 0),
      0u)
      << opts.str();
  std::ostringstream p0;
  p0 << r.probes[0];
  EXPECT_EQ(p0.str().rfind(r.probes[0].name + ": WS-PSNR inf dB, SSIM 1", 0), 0u) << p0.str();
  EXPECT_NEAR(r.probes[0].ssim, 1.0, 1e-9);
  EXPECT_EQ(r.probes[0].fallback_fraction, 0.0);
  // Leave-one-out: probe 0 is predicted by probe 1's colour (0.5, not 0.25).
  o.leave_one_out = true;
  const ScoreReport loo = score(m, dir.path("layout.json"), l, o);
  const double expected = 10 * std::log10(1 / (0.25 * 0.25));
  EXPECT_NEAR(loo.probes[0].ws_psnr_db, expected, 1e-3);
  // The written render, compared by an independent computation (OIIO's
  // reader, a plain loop), gives the reported WS-PSNR to 0.1 dB.
  auto in = OIIO::ImageInput::open(dir.path("renders/p0.exr"));
  ASSERT_TRUE(in);
  const int W = in->spec().width, H = in->spec().height, C = in->spec().nchannels;
  std::vector<float> px(std::size_t(W) * H * C);
  ASSERT_TRUE(in->read_image(0, 0, 0, C, OIIO::TypeDesc::FLOAT, px.data()));
  double se = 0, ws = 0;
  for (int y = 0; y < H; ++y) {
    const double w = std::cos((y + 0.5 - H / 2.0) * M_PI / H);
    for (int x = 0; x < W; ++x) {
      const float* p = &px[(std::size_t(y) * W + x) * C];
      if (p[3] <= 0) continue;
      for (int k = 0; k < 3; ++k) se += w * (p[k] - 0.25) * (p[k] - 0.25);
      ws += 3 * w;
    }
  }
  EXPECT_NEAR(10 * std::log10(ws / se), loo.probes[0].ws_psnr_db, 0.1);
}

#include "projector/evaluate/flip.h"

TEST(ImageMetrics, FlipIsZeroForEqualImagesAndMatchesTheColourFormulaOnFlatOnes) {
  Image a(64, 32, 3, 0.0f), b(64, 32, 3, 1.0f);
  EXPECT_NEAR(flip(a, a).mean, 0.0, 1e-6);
  // Flat black against flat white: no features, so the error is the
  // redistributed colour term alone. HyAB of Hunt-adjusted L*a*b*: 100 (L
  // only); the green-blue distance from their CIELAB values.
  auto lab = [](double r, double g, double bl) {
    const double X = 0.4124564 * r + 0.3575761 * g + 0.1804375 * bl, Y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * bl,
                 Z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * bl;
    auto f = [](double t) {
      return t > std::pow(6.0 / 29, 3) ? std::cbrt(t) : t / (3 * std::pow(6.0 / 29, 2)) + 4.0 / 29;
    };
    const double fx = f(X / 0.950428545), fy = f(Y), fz = f(Z / 1.088900371);
    const double L = 116 * fy - 16;
    return std::array<double, 3>{L, 0.01 * L * 500 * (fx - fy), 0.01 * L * 200 * (fy - fz)};
  };
  const auto g = lab(0, 1, 0), bl = lab(0, 0, 1);
  const double cmax = std::pow(std::abs(g[0] - bl[0]) + std::hypot(g[1] - bl[1], g[2] - bl[2]), 0.7);
  const double de = std::pow(100.0, 0.7);
  const double expected = de < 0.4 * cmax ? 0.95 / (0.4 * cmax) * de : 0.95 + (de - 0.4 * cmax) / (0.6 * cmax) * 0.05;
  EXPECT_NEAR(flip(a, b).mean, expected, 1e-3);
  // A small grey step: more error where an edge appears than on flat ground.
  Image c(64, 32, 3, 0.5f), d = c;
  for (int y = 0; y < 32; ++y)
    for (int x = 32; x < 64; ++x) d.at(x, y)[0] = d.at(x, y)[1] = d.at(x, y)[2] = 0.6f;
  const FlipResult r = flip(c, d, 20.0);  // 20 pixels per degree: a headset's
  EXPECT_GT(r.map.at(32, 16)[0], r.map.at(48, 16)[0]);
  EXPECT_NEAR(r.map.at(8, 16)[0], 0.0, 1e-6);
}

TEST(Silhouette, ABoxTurnedByAKnownAngleGivesTheExpectedChamfer) {
  // A box reaching far above and below the viewer: its contour is two
  // meridian segments, and turning it about the viewer's vertical axis by
  // theta moves them by theta in longitude. The angular distance from a
  // point at latitude lat to a meridian theta away is asin(cos(lat) sin(theta)).
  const double theta = 3.0 * M_PI / 180;
  auto box = [&](double turn) {
    // 2 m wide and deep, 2e5 m tall, its near face 9 m away; turned about +Y.
    const glm::dvec3 lo(-1.0, -1e5, -11.0);
    meshprep::Mesh m = testutil::make_cube(lo, 1.0);
    for (auto& p : m.positions) p = lo + (p - lo) * glm::dvec3(2.0, 2e5, 2.0);
    meshprep::Mesh out;
    out.append(m, glm::rotate(glm::dmat4(1.0), -turn, glm::dvec3(0, 1, 0)), 0);
    return out;
  };
  const int W = 2048, H = W / 2;
  const DepthView a = render_depth_view(RayScene(box(0.0)), glm::dvec3(0.0), W);
  const DepthView b = render_depth_view(RayScene(box(theta)), glm::dvec3(0.0), W);
  // The expected mean over A's contour pixels, row by row.
  const std::vector<char> ca = contour_pixels(a);
  double sum = 0;
  int count = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (ca[std::size_t(y) * W + x]) {
        const double lat = M_PI / 2 - M_PI * (y + 0.5) / H;
        sum += std::asin(std::cos(lat) * std::sin(theta));
        ++count;
      }
  ASSERT_GT(count, H);  // both edges, every row
  const double expected = sum / count * 180 / M_PI;
  const ViewpointSilhouette r = compare_depth_views(a, b, {});
  EXPECT_NEAR(r.contour_chamfer_deg, expected, 360.0 / W) << "expected " << expected;
}

TEST(Silhouette, ErrorsAreChargedToThePieceThatMakesThem) {
  // Two spheres before a wall; the simplified mesh keeps the left sphere and
  // the wall exactly, grows the right sphere and adds a box where the dense
  // mesh shows nothing.
  const glm::dvec3 eye(0, 1.5, 0);
  meshprep::Mesh dense = uv_sphere({-3, 1.5, -6}, 1.0, 128, 64);
  dense.append(uv_sphere({3, 1.5, -6}, 1.0, 128, 64), glm::dmat4(1.0), 0);
  const std::size_t sphere_faces = dense.face_count() / 2;
  const meshprep::Mesh wall = rect(-8, 8, -2, 5, 9);
  dense.append(wall, glm::dmat4(1.0), 0);
  meshprep::Mesh simple = uv_sphere({-3, 1.5, -6}, 1.0, 128, 64);
  simple.append(uv_sphere({3, 1.5, -6}, 1.1, 128, 64), glm::dmat4(1.0), 0);
  simple.append(wall, glm::dmat4(1.0), 0);
  simple.append(testutil::make_cube({-0.25, 6.0, -8}, 0.5), glm::dmat4(1.0), 0);
  const Layout l = testutil::layout_of({eye});
  SilhouetteOptions o;
  o.width = 1024;
  o.by_piece = true;
  const SilhouetteReport r = silhouette(dense, simple, l, o);
  ASSERT_GT(r.mean.contour_chamfer_deg, 0.01);
  ASSERT_GT(r.mean.wrong_surface, 0.0);
  // The grown sphere (piece 1) carries the errors, though where it grew the
  // dense render shows the wall (piece 2) behind it; the left one has none.
  ASSERT_FALSE(r.pieces.empty());
  const PieceSilhouette& p = r.pieces[0];
  EXPECT_EQ(p.piece, 1u);
  EXPECT_EQ(p.faces, sphere_faces);
  std::ostringstream printed, opts;
  printed << p;
  EXPECT_EQ(printed.str().rfind("piece 1 (" + std::to_string(sphere_faces) + " faces, Box3[(", 0), 0u) << printed.str();
  opts << o;
  EXPECT_EQ(opts.str(),
            "SilhouetteOptions[1024 wide, depth tolerance 0.02, contour threshold 0.05, contour F within 0.5 deg, "
            "chamfer capped at 2 deg, 0 walk samples, seed 1, by piece]");
  EXPECT_NEAR(p.bounds.center().x, 3.0, 1e-9);
  EXPECT_NEAR(p.wrong_surface, r.mean.wrong_surface, 1e-12) << "the rim over the wall is the sphere's";
  for (const PieceSilhouette& q : r.pieces) EXPECT_NE(q.piece, 0u) << "the left sphere did not change";
  // The box is charged to nothing; the shares add up to the means.
  const ViewpointSilhouette& u = r.unattributed;
  EXPECT_GT(u.coverage_error, 0.0);
  EXPECT_GT(u.contour_chamfer_deg, 0.0);
  double cov = u.coverage_error, wrong = u.wrong_surface, chamfer = u.contour_chamfer_deg;
  for (const PieceSilhouette& q : r.pieces)
    cov += q.coverage_error, wrong += q.wrong_surface, chamfer += q.contour_chamfer_deg;
  EXPECT_NEAR(cov, r.mean.coverage_error, 1e-12);
  EXPECT_NEAR(wrong, r.mean.wrong_surface, 1e-12);
  EXPECT_NEAR(chamfer, r.mean.contour_chamfer_deg, 1e-12);
  // Against itself nothing is charged to anything.
  const SilhouetteReport same = silhouette(dense, dense, l, o);
  EXPECT_TRUE(same.pieces.empty());
  EXPECT_EQ(same.unattributed.contour_chamfer_deg, 0.0);
  EXPECT_EQ(same.unattributed.coverage_error, 0.0);
  std::ostringstream s;
  s << same;
  EXPECT_EQ(s.str().rfind("SilhouetteReport[" + std::to_string(same.viewpoints.size()) +
                              " viewpoints, mean coverage 0, wrong surface 0, chamfer 0 deg, 0 pieces with a share, ",
                          0),
            0u)
      << s.str();
  std::ostringstream v;
  v << r.viewpoints[0];
  EXPECT_EQ(v.str().rfind(r.viewpoints[0].name + " (", 0), 0u) << v.str();
  EXPECT_NE(v.str().find("chamfer "), std::string::npos) << v.str();
}

TEST(Silhouette, SeveralSimplifiedMeshesScoreAsEachAlone) {
  // The dense views are rendered once for all; each report is the one its
  // mesh gets alone, piece by piece.
  meshprep::Mesh dense = uv_sphere({-3, 1.5, -6}, 1.0, 64, 32);
  dense.append(uv_sphere({3, 1.5, -6}, 1.0, 64, 32), glm::dmat4(1.0), 0);
  meshprep::Mesh grown = uv_sphere({-3, 1.5, -6}, 1.0, 64, 32);
  grown.append(uv_sphere({3, 1.5, -6}, 1.2, 64, 32), glm::dmat4(1.0), 0);
  const meshprep::Mesh coarse = uv_sphere({-3, 1.5, -6}, 1.0, 8, 4);
  const Layout l = testutil::layout_of({{0, 1.5, 0}, {0, 3, -2}});
  SilhouetteOptions o;
  o.width = 256;
  o.by_piece = true;
  const std::vector<SilhouetteReport> both = silhouettes(dense, {&grown, &coarse}, l, o);
  ASSERT_EQ(both.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const SilhouetteReport alone = silhouette(dense, k == 0 ? grown : coarse, l, o);
    EXPECT_GT(alone.mean.contour_chamfer_deg, 0.0);
    EXPECT_EQ(both[k].mean.coverage_error, alone.mean.coverage_error) << k;
    EXPECT_EQ(both[k].mean.wrong_surface, alone.mean.wrong_surface) << k;
    EXPECT_EQ(both[k].mean.contour_chamfer_deg, alone.mean.contour_chamfer_deg) << k;
    ASSERT_EQ(both[k].pieces.size(), alone.pieces.size()) << k;
    for (std::size_t i = 0; i < alone.pieces.size(); ++i) {
      EXPECT_EQ(both[k].pieces[i].piece, alone.pieces[i].piece);
      EXPECT_EQ(both[k].pieces[i].contour_chamfer_deg, alone.pieces[i].contour_chamfer_deg);
    }
  }
  EXPECT_NE(both[0].mean.contour_chamfer_deg, both[1].mean.contour_chamfer_deg);
  o.images_dir = testing::TempDir() + "/two_meshes";
  EXPECT_THROW(silhouettes(dense, {&grown, &coarse}, l, o), std::invalid_argument);
}
