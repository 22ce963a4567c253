// Probe image filters, the fast float approximations and the probe score,
// against plain double-precision formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "projector/render/fast_math.h"
#include "projector/raytrace/latlong.h"
#include "projector/render/probe_image.h"
#include "projector/render/probe_score.h"

using namespace projector;

namespace {
/// A W x W/2 image whose red channel is f(x, y) at texel centres.
template <class F>
Image image_of(int w, F f) {
  Image im(w, w / 2, 3, 0.0f);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < w; ++x) im.at(x, y)[0] = float(f(x + 0.5, y + 0.5));
  return im;
}
glm::vec2 uv_at(double x, double y, int w) { return {float(x / w), float(y / (w / 2))}; }
}  // namespace

TEST(ProbeImage, BicubicGivesTexelCentresBackAndFollowsARampExactly) {
  const int w = 64;
  // A ramp in y (no wrap question) plus a bump in x that is periodic.
  const ProbeImage p(image_of(w, [](double x, double y) { return 0.1 + 0.01 * y; }));
  for (double y : {5.5, 6.0, 6.25, 17.8})
    for (double x : {3.5, 10.2, 40.0}) EXPECT_NEAR(p.sample_bicubic_uv(uv_at(x, y, w)).x, 0.1 + 0.01 * y, 2e-4);
  // Catmull-Rom (Keys' a = -1/2) reproduces quadratics, which bilinear
  // misses by a eighth of the curvature between centres.
  const ProbeImage quad(image_of(w, [](double, double y) { return 0.05 * (y - 16) * (y - 16); }));
  for (double y : {15.25, 16.75, 17.6}) {
    const double want = 0.05 * (y - 16) * (y - 16);
    EXPECT_NEAR(quad.sample_bicubic_uv(uv_at(20.5, y, w)).x, want, 1.5e-3) << y;
    EXPECT_GT(std::abs(quad.sample_uv(uv_at(20.5, y, w)).x - want), 3e-3) << y;  // the test can tell them apart
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> v(0.0f, 1.0f);
  Image noise(w, w / 2, 3, 0.0f);
  for (float& x : noise.pixels) x = v(rng);
  const ProbeImage q(noise);
  for (int y : {2, 9, 30})
    for (int x : {0, 7, 63}) EXPECT_NEAR(q.sample_bicubic_uv(uv_at(x + 0.5, y + 0.5, w)).x, noise.at(x, y)[0], 1e-3);
}

TEST(ProbeImage, BicubicIsContinuousAcrossTheSeamAndFiniteAtThePoles) {
  const int w = 128;
  const ProbeImage p(image_of(w, [w](double x, double) { return 0.5 + 0.4 * std::sin(2 * M_PI * x / w); }));
  const float left = p.sample_bicubic_uv({1e-5f, 0.5f}).x, right = p.sample_bicubic_uv({1.0f - 1e-5f, 0.5f}).x;
  EXPECT_NEAR(left, right, 1e-3);
  EXPECT_NEAR(left, 0.5f, 1e-3);  // sin(0)
  for (float v : {0.0f, 1e-6f, 1.0f}) EXPECT_TRUE(std::isfinite(p.sample_bicubic_uv({0.3f, v}).x));
}

TEST(ProbeImage, MipLevelsAverageWhatAPointLookupWouldAlias) {
  const int w = 64;
  // A one-texel checkerboard: a point lookup gives 0 or 1, its 2 x 2 box 0.5.
  const ProbeImage p(image_of(w, [](double x, double y) { return (int(x) + int(y)) % 2 ? 1.0 : 0.0; }));
  EXPECT_EQ(p.levels(), 6);  // 64x32 .. 2x1
  const glm::vec2 uv = uv_at(10.5, 7.5, w);
  EXPECT_NEAR(p.sample_uv_lod(uv, 0.0f).x, 1.0f, 1e-6);
  for (float lod : {1.0f, 1.5f, 2.0f, 3.7f}) EXPECT_NEAR(p.sample_uv_lod(uv, lod).x, 0.5f, 1e-3) << lod;
  // Between level 0 and 1 the lookup blends linearly.
  EXPECT_NEAR(p.sample_uv_lod(uv, 0.25f).x, 0.75f * 1.0f + 0.25f * 0.5f, 1e-3);
  // The footprint filter: bicubic (exact at the centre) below a footprint of 2 texels, the pyramid above.
  EXPECT_NEAR(p.sample_footprint(uv, -2.0f).x, 1.0f, 1e-3);
  EXPECT_NEAR(p.sample_footprint(uv, 2.0f).x, 0.5f, 1e-3);
  // The pyramid costs a third more than the image.
  EXPECT_NEAR(double(p.bytes()) / (64 * 32 * 6), 4.0 / 3.0, 0.01);
}

TEST(FastMath, ErrorsStayWithinTheirStatedBounds) {
  double worst_atan = 0, worst_acos = 0, worst_log = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double a = 2 * M_PI * i / 20000 - M_PI;
    for (double r : {1e-6, 1.0, 1e6}) {
      const float y = float(r * std::sin(a)), x = float(r * std::cos(a));
      worst_atan = std::max(worst_atan, std::abs(fast_atan2(y, x) - std::atan2(double(y), double(x))));
    }
    const double c = -1.0 + 2.0 * i / 20000;
    worst_acos = std::max(worst_acos, std::abs(fast_acos(float(c)) - std::acos(c)));
    const double l = std::exp(-30.0 + 60.0 * i / 20000);
    worst_log = std::max(worst_log, std::abs(fast_log(float(l)) - std::log(double(float(l)))));
  }
  EXPECT_LT(worst_atan, 1e-5);
  EXPECT_LT(worst_acos, 7e-5);
  EXPECT_LT(worst_log, 1e-4);
  // The seam of the lat-long coordinates: -Z is u = 0.5; directions just
  // either side of +Z land at the two edges, never outside [0, 1).
  EXPECT_NEAR(fast_latlong_uv({0, 0, -1}).x, 0.5f, 1e-6);
  const float l = fast_latlong_uv(glm::normalize(glm::vec3(-1e-6f, 0, 1))).x;
  const float r = fast_latlong_uv(glm::normalize(glm::vec3(1e-6f, 0, 1))).x;
  EXPECT_GE(l, 0.0f);
  EXPECT_LT(r, 1.0f);
  EXPECT_TRUE(l < 1e-4f || l > 1 - 1e-4f);
  EXPECT_NEAR(fast_latlong_uv({0, 1, 0}).y, 0.0f, 1e-6);
  EXPECT_NEAR(fast_latlong_uv({0, -1, 0}).y, 1.0f, 1e-6);
}

TEST(ProbeScore, BatchEqualsTheDocumentedFormulaInDouble) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  ProbeSoA probes;
  for (int k = 0; k < 11; ++k) {  // not a multiple of the vector width
    probes.x.push_back(float(u(rng))), probes.y.push_back(float(u(rng))), probes.z.push_back(float(u(rng)));
    probes.log_weight.push_back(float(0.1 * k));
    probes.exact_angle.push_back(k == 3 ? 0.5f : 1e-3f);
  }
  constexpr int n = 37, stride = 64;
  std::vector<float> q[10];
  for (auto& a : q) a.resize(n);
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 p(u(rng), u(rng), u(rng)), nn = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const glm::dvec3 v = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    q[0][i] = float(p.x), q[1][i] = float(p.y), q[2][i] = float(p.z);
    q[3][i] = float(nn.x), q[4][i] = float(nn.y), q[5][i] = float(nn.z);
    q[6][i] = float(v.x), q[7][i] = float(v.y), q[8][i] = float(v.z);
    q[9][i] = float(std::log(1.0 + i));
  }
  std::vector<float> out(6 * probes.size() * stride);
  const std::size_t pl = probes.size() * stride;
  ScoreWeights w;
  w.incidence = 0.3;  // every term in play
  score_probes(probes, PointBatch{n, q[0].data(), q[1].data(), q[2].data(), q[3].data(), q[4].data(), q[5].data(),
                                  q[6].data(), q[7].data(), q[8].data(), q[9].data()},
               w, ProbeScores{&out[0], &out[pl], &out[2 * pl], &out[3 * pl], &out[4 * pl], &out[5 * pl]}, stride);
  for (std::size_t k = 0; k < probes.size(); ++k)
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 d(q[0][i] - probes.x[k], q[1][i] - probes.y[k], q[2][i] - probes.z[k]);
      const double dist = glm::length(d);
      const glm::dvec3 dir = d / dist;
      const double ci = -(q[3][i] * dir.x + q[4][i] * dir.y + q[5][i] * dir.z);
      const double angle = std::acos(std::clamp(q[6][i] * dir.x + q[7][i] * dir.y + q[8][i] * dir.z, -1.0, 1.0));
      const double lr = std::log(dist / std::max(ci, 0.05)) - q[9][i];
      double cost = (lr > 0 ? w.resolution : w.closer) * lr + w.angle * angle + w.incidence * (1 - ci) -
                    probes.log_weight[k];
      const std::size_t o = k * stride + i;
      ASSERT_NEAR(out[o], dist, 1e-5 * dist);
      ASSERT_NEAR(out[pl + o], ci, 1e-5);
      if (angle < probes.exact_angle[k])
        ASSERT_EQ(out[2 * pl + o], -1e30f);
      else
        ASSERT_NEAR(out[2 * pl + o], cost, 1e-3) << k << " " << i;
      ASSERT_NEAR(out[3 * pl + o], dir.x, 1e-5);
    }
}
