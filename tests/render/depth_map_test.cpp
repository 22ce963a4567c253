// Depth maps: cube-map convention, baking on analytic scenes, every encoding
// (in memory and through files), and the biased visibility test.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "projector/raytrace/cubemap.h"
#include "projector/render/depth_map.h"
#include "tests/test_util.h"

using namespace projector;

namespace {
/// An inward-facing box (a closed room) of half-size `h` around the origin.
meshprep::Mesh room(double h) {
  meshprep::Mesh m = testutil::make_cube(glm::dvec3(-h), 2 * h);
  for (auto& f : m.faces) std::swap(f.y, f.z);
  return m;
}
}  // namespace

TEST(Cubemap, RoundTripAndSolidAngles) {
  for (int face = 0; face < 6; ++face)
    for (double s : {0.01, 0.3, 0.5, 0.99})
      for (double t : {0.02, 0.5, 0.77}) {
        const CubeCoord c = cube_coords(cube_direction(face, s, t));
        EXPECT_EQ(c.face, face);
        EXPECT_NEAR(c.s, s, 1e-12);
        EXPECT_NEAR(c.t, t, 1e-12);
      }
  const int res = 32;
  double total = 0;
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) total += 6 * cube_texel_solid_angle(i, j, res);
  EXPECT_NEAR(total, 4 * M_PI, 1e-9);
  EXPECT_EQ(cube_coords({1, 0, 0}).face, 0);
  EXPECT_EQ(cube_coords({0, -1, 0}).face, 3);
  EXPECT_EQ(cube_coords({0, 0, -1}).face, 5);
}

TEST(DepthMap, BakesEuclideanDistanceNotZDepth) {
  const meshprep::Mesh m = room(2.0);
  const RayScene scene(m);
  for (DepthKind kind : {DepthKind::LatLong, DepthKind::Cubemap}) {
    const DepthMap d = bake_depth(scene, glm::dvec3(0.0), kind, kind == DepthKind::LatLong ? 64 : 16);
    for (int y = 0; y < d.height; ++y)
      for (int x = 0; x < d.width; ++x) {
        const glm::dvec3 dir = d.texel_direction(x, y);
        const double expected = 2.0 / std::max({std::abs(dir.x), std::abs(dir.y), std::abs(dir.z)});
        ASSERT_NEAR(d.distance[std::size_t(y) * d.width + x], expected, 1e-4)
            << to_string(kind) << " " << x << "," << y;
      }
  }
}

TEST(DepthMap, TheBiasPrintsItsTerms) {
  DepthBias b;
  b.distance = 0.02f;
  std::ostringstream s;
  s << b;
  EXPECT_EQ(s.str(), "DepthBias[distance 0.02 x d, slope 0.5, relative 2, max slope tan 4]");
}

TEST(DepthMap, NoSurfaceIsInfinity) {
  const meshprep::Mesh m = testutil::make_cube(glm::dvec3(5, -0.5, -0.5), 1.0);
  const RayScene scene(m);
  const DepthMap d = bake_depth(scene, glm::dvec3(0.0), DepthKind::LatLong, 64);
  EXPECT_TRUE(std::isinf(d.lookup({0, 1, 0})));
  EXPECT_NEAR(d.lookup({1, 0, 0}), 5.0f, 0.05f);  // the texel centre is a little off +X
}

TEST(DepthMap, EncodingsStayWithinTheirStatedError) {
  DepthMap m;
  m.width = 512;
  m.height = 1;
  m.res = 512;
  for (int i = 0; i < 512; ++i) m.distance.push_back(0.06f * std::pow(1.02f, float(i)));  // 6 cm .. ~1.5 km
  m.distance.back() = DepthMap::kNone;
  for (DepthEncoding e : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16, DepthEncoding::Rgba8}) {
    const DepthMap q = encode_decode(m, e);
    EXPECT_TRUE(std::isinf(q.distance.back())) << to_string(e) << ": no surface must stay no surface";
    double worst = 0;
    for (int i = 0; i + 1 < 512; ++i) {
      const float d = m.distance[i];
      const double rel = std::abs(q.distance[i] - d) / d;
      worst = std::max(worst, rel / encoding_relative_error(q, d));
    }
    EXPECT_LE(worst, 1.0) << to_string(e) << ": error beyond the bound the bias uses";
  }
  // Half floats overflow at 65504 m: beyond is "no surface".
  DepthMap far = m;
  far.distance = {70000.0f};
  far.width = 1;
  EXPECT_TRUE(std::isinf(encode_decode(far, DepthEncoding::F16).distance[0]));
}

TEST(DepthMap, FilesRoundTripInEveryEncoding) {
  testutil::ScratchDir dir;
  const meshprep::Mesh mesh = room(3.0);
  const RayScene scene(mesh);
  for (DepthKind kind : {DepthKind::LatLong, DepthKind::Cubemap}) {
    const DepthMap d = bake_depth(scene, glm::dvec3(0.5, 0.2, -0.1), kind, kind == DepthKind::LatLong ? 128 : 32);
    for (DepthEncoding e : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16, DepthEncoding::Rgba8}) {
      const std::string p =
          dir.path(std::string("d_") + to_string(kind) + "_" + to_string(e) + depth_file_extension(e));
      write_depth_map(p, d, e);
      const DepthMap r = read_depth_map(p);
      const DepthMap expected = encode_decode(d, e);
      EXPECT_EQ(r.kind, kind);
      EXPECT_EQ(r.encoding, e);
      ASSERT_EQ(r.distance.size(), expected.distance.size());
      for (std::size_t i = 0; i < r.distance.size(); ++i)
        ASSERT_NEAR(r.distance[i], expected.distance[i], 1e-6 * expected.distance[i]) << p << " texel " << i;
    }
  }
  EXPECT_EQ(testutil::count_temporaries(dir.dir()), 0);
}

TEST(DepthMap, BadFilesAreInputErrors) {
  testutil::ScratchDir dir;
  testutil::expect_input_error([&] { read_depth_map(dir.path("none.exr")); }, dir.path("none.exr"), "no such file");
  testutil::write_text(dir.path("junk.png"), "not a png at all");
  testutil::expect_input_error([&] { read_depth_map(dir.path("junk.png")); }, dir.path("junk.png"), "cannot read");
}

TEST(DepthVisibility, OccluderRejectsTheProbeInEveryEncoding) {
  // A wall at z = -5 and, from the probe, a small occluder at z = -2 in front
  // of its centre: the wall behind the occluder is hidden, the rest seen.
  meshprep::Mesh m = testutil::make_grid(4, 10.0);  // XZ plane: rotate into a wall
  for (auto& p : m.positions) p = glm::dvec3(p.x - 5.0, p.z - 5.0, -5.0);
  meshprep::Mesh occ = testutil::make_cube(glm::dvec3(-0.5, -0.5, -2.5), 1.0);
  m.append(occ, glm::dmat4(1.0), 100);
  const RayScene scene(m);
  const DepthMap d = bake_depth(scene, glm::dvec3(0.0), DepthKind::LatLong, 1024);
  for (DepthEncoding e : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16, DepthEncoding::Rgba8}) {
    const DepthMap q = encode_decode(d, e);
    const glm::vec3 hidden = glm::normalize(glm::vec3(0.05f, 0.02f, -5.0f));
    EXPECT_FALSE(depth_visible(q, hidden, glm::length(glm::vec3(0.05f, 0.02f, -5.0f)), 1.0f)) << to_string(e);
    const glm::vec3 seen_p(3.0f, 1.0f, -5.0f);
    EXPECT_TRUE(depth_visible(q, glm::normalize(seen_p), glm::length(seen_p), -glm::normalize(seen_p).z))
        << to_string(e);
    // The occluder's own front is seen.
    EXPECT_TRUE(depth_visible(q, glm::vec3(0, 0, -1), 1.5f, 1.0f)) << to_string(e);
  }
}

TEST(DepthVisibility, GrazingGroundIsNotSelfShadowed) {
  // Ground seen from 1.7 m out to 40 m: the slope-scaled bias must keep it visible.
  const meshprep::Mesh g = [] {
    meshprep::Mesh m = testutil::make_grid(64, 100.0);
    for (auto& p : m.positions) p -= glm::dvec3(50.0, 0.0, 50.0);
    return m;
  }();
  const RayScene scene(g);
  const glm::dvec3 probe(0, 1.7, 0);
  for (DepthEncoding e : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16}) {
    const DepthMap q = encode_decode(bake_depth(scene, probe, DepthKind::LatLong, 1024), e);
    int rejected = 0, tested = 0;
    for (double r = 2.0; r < 40.0; r *= 1.1)
      for (double a = 0; a < 6.28; a += 0.37) {
        const glm::dvec3 p(r * std::cos(a), 0.0, r * std::sin(a));
        const glm::vec3 v(p - probe);
        const float dist = glm::length(v);
        ++tested;
        rejected += !depth_visible(q, v / dist, dist, 1.7f / dist);
      }
    EXPECT_EQ(rejected, 0) << to_string(e) << " rejected " << rejected << " of " << tested;
  }
}

TEST(DepthMap, F16CannotHoldSurfacesBeyond65504MetresAndSaysSo) {
  // A wall 1 km away and one 70 km away, in every encoding.
  for (const double far : {1000.0, 70000.0}) {
    const meshprep::Mesh wall = testutil::make_cube(glm::dvec3(far, -far, -far), 2 * far);  // +-45 deg seen
    const RayScene scene(wall);
    const DepthMap d = bake_depth(scene, glm::dvec3(0.0), DepthKind::LatLong, 64);
    for (DepthEncoding e : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16, DepthEncoding::Rgba8}) {
      const std::string why = encoding_range_problem(d, e);
      const bool overflows = e == DepthEncoding::F16 && far > 65504;
      EXPECT_EQ(why.empty(), !overflows) << far << " " << to_string(e) << ": " << why;
      if (overflows) {
        EXPECT_NE(why.find("beyond f16's largest value (65504 m): use f32 or u16"), std::string::npos) << why;
        continue;
      }
      // What an encoding that holds the range gives back stays within its stated error.
      const DepthMap back = encode_decode(d, e);
      const float at = d.lookup({1, 0, 0}), got = back.lookup({1, 0, 0});
      EXPECT_LE(std::abs(got - at) / at, encoding_relative_error(back, at)) << far << " " << to_string(e);
    }
  }
}
