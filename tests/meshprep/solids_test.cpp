// Solids: closed, consistently oriented parts with their normals out.
#include "meshprep/solids.h"

#include <gtest/gtest.h>

#include <sstream>

#include "meshprep/stats.h"

#include "tests/test_util.h"

using meshprep::Mesh;
using meshprep::Solids;

namespace {

Mesh flipped(Mesh m) {
  for (auto& t : m.faces) std::swap(t.y, t.z);
  return m;
}

/// The same faces, each with corners of its own (an export unwelded at
/// every edge).
Mesh unwelded(const Mesh& m) {
  Mesh loose;
  for (const auto& t : m.faces) {
    const auto base = static_cast<std::uint32_t>(loose.positions.size());
    for (int k = 0; k < 3; ++k) loose.positions.push_back(m.positions[t[k]]);
    loose.faces.emplace_back(base, base + 1, base + 2);
  }
  return loose;
}

}  // namespace

TEST(Solids, AClosedCubeIsOneAndAnOpenOrInsideOutOrMisorientedOneIsNone) {
  const Mesh cube = testutil::make_cube({1, 2, 3}, 2.0);
  const Solids s = meshprep::find_solids(cube);
  ASSERT_EQ(s.bounds.size(), 1u);
  EXPECT_EQ(s.faces_in_solids, 12u);
  for (const std::uint32_t id : s.face_solid) EXPECT_EQ(id, 0u);
  EXPECT_EQ(s.bounds[0].min, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.bounds[0].max, glm::dvec3(3, 4, 5));
  EXPECT_TRUE(s.outside(0, {0, 3, 4}));
  EXPECT_FALSE(s.outside(0, {2, 3, 4}));
  std::ostringstream os;
  os << s;
  EXPECT_EQ(os.str(), "Solids[1 solids, 12 of 12 faces]");

  Mesh open = cube;
  open.faces.pop_back();
  EXPECT_EQ(meshprep::find_solids(open).faces_in_solids, 0u);
  EXPECT_EQ(meshprep::find_solids(flipped(cube)).faces_in_solids, 0u);  // normals in: a room, not a solid
  Mesh one_flipped = cube;
  std::swap(one_flipped.faces[5].y, one_flipped.faces[5].z);
  EXPECT_EQ(meshprep::find_solids(one_flipped).faces_in_solids, 0u);
  Mesh doubled = cube;  // a third face on an edge
  doubled.faces.push_back(doubled.faces[0]);
  EXPECT_EQ(meshprep::find_solids(doubled).faces_in_solids, 0u);
  Mesh degenerate = cube;
  degenerate.faces[0].y = degenerate.faces[0].x;
  EXPECT_EQ(meshprep::find_solids(degenerate).faces_in_solids, 0u);
}

TEST(Solids, PartsJoinAcrossEdgesNotVertices) {
  // Two cubes sharing a corner vertex are two solids; a sphere is one; an
  // unwelded copy (each face its own corners) is open everywhere.
  Mesh m = testutil::make_cube({0, 0, 0}, 1.0);
  Mesh other = testutil::make_cube({1, 1, 1}, 1.0);
  m.append(other, glm::dmat4(1.0), 12);
  // Weld the second cube's (1, 1, 1) corner onto the first's.
  std::uint32_t a = 0, b = 0;
  for (std::uint32_t v = 0; v < 8; ++v)
    if (m.positions[v] == glm::dvec3(1, 1, 1)) a = v;
  for (std::uint32_t v = 8; v < 16; ++v)
    if (m.positions[v] == glm::dvec3(1, 1, 1)) b = v;
  for (auto& t : m.faces)
    for (int k = 0; k < 3; ++k)
      if (t[k] == b) t[k] = a;
  const Solids two = meshprep::find_solids(m);
  ASSERT_EQ(two.bounds.size(), 2u);
  EXPECT_EQ(two.face_solid[0], 0u);
  EXPECT_EQ(two.face_solid[12], 1u);

  const Mesh sphere = testutil::make_sphere(24, 12, 1.0);
  EXPECT_EQ(meshprep::find_solids(sphere).faces_in_solids, sphere.face_count());
  EXPECT_EQ(meshprep::find_solids(unwelded(sphere)).faces_in_solids, 0u);
}

TEST(Solids, FarFromTheOriginASmallCubeIsStillOne) {
  // 1 cm at 1000 km: about the origin the volume's products would be
  // 1e12 x 1e6 and lose the 1e-6 m^3 entirely; about the bounds' centre
  // they keep it.
  const Mesh cube = testutil::make_cube({1e6, 2e6, -1e6}, 0.01);
  EXPECT_EQ(meshprep::find_solids(cube).faces_in_solids, 12u);
  EXPECT_EQ(meshprep::find_solids(flipped(cube)).faces_in_solids, 0u);
}

TEST(Solids, InfoCountsThemWeldedByPosition) {
  // A cube exported unwelded (each face its own corners) is open as
  // indexed; welded by position it is one solid, as compute_stats (and
  // panoprep info) reports it. Turned inside out it is none.
  const Mesh loose = unwelded(testutil::make_cube({0, 0, 0}, 1.0));
  EXPECT_EQ(meshprep::find_solids(loose).faces_in_solids, 0u);
  const meshprep::MeshStats s = meshprep::compute_stats(loose);
  EXPECT_EQ(s.welded_solids, 1u);
  EXPECT_EQ(s.welded_faces_in_solids, 12u);
  EXPECT_EQ(meshprep::compute_stats(flipped(loose)).welded_solids, 0u);
}

TEST(Solids, InRandomSoupsEverySolidIsClosedOrientedAndOutward) {
  // Cubes, some inside out, some sharing a corner or an edge with a soup
  // of random triangles over their corners: every face found in a solid
  // has each edge run back by exactly one face and the same way by none,
  // its solid encloses a positive volume, and the cubes the soup left
  // alone are all found.
  testutil::Xorshift rng(99);
  auto rnd = [&] { return rng.uniform(); };
  for (int trial = 0; trial < 200; ++trial) {
    Mesh m;
    std::vector<int> kind;  // per cube: 0 outward, 1 inside out
    for (int c = 0; c < 6; ++c) {
      Mesh cube = testutil::make_cube({3.0 * c, 0, 0}, 1.0);
      kind.push_back(rnd() < 0.3);
      if (kind.back()) cube = flipped(cube);
      m.append(cube, glm::dmat4(1.0), static_cast<std::uint32_t>(m.face_count()));
    }
    std::vector<char> touched(6, 0);
    for (int i = 0, n = int(rnd() * 6); i < n; ++i) {
      glm::uvec3 t;
      for (int k = 0; k < 3; ++k) t[k] = static_cast<std::uint32_t>(rnd() * 48);
      m.faces.push_back(t);
      m.face_source.push_back(static_cast<std::uint32_t>(m.face_source.size()));
      for (int k = 0; k < 3; ++k) touched[t[k] / 8] = 1;
    }
    const Solids s = meshprep::find_solids(m);
    std::vector<double> volume(s.bounds.size(), 0.0);
    for (std::uint32_t f = 0; f < m.face_count(); ++f) {
      if (s.face_solid[f] == Solids::kNotSolid) continue;
      const glm::uvec3 t = m.faces[f];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[k], b = t[(k + 1) % 3];
        int same = 0, back = 0;
        for (std::uint32_t g = 0; g < m.face_count(); ++g)
          for (int kk = 0; kk < 3; ++kk) {
            same += g != f && m.faces[g][kk] == a && m.faces[g][(kk + 1) % 3] == b;
            back += m.faces[g][kk] == b && m.faces[g][(kk + 1) % 3] == a;
          }
        ASSERT_EQ(same, 0) << "trial " << trial << " face " << f;
        ASSERT_EQ(back, 1) << "trial " << trial << " face " << f;
      }
      const glm::dvec3 c = s.bounds[s.face_solid[f]].center();
      volume[s.face_solid[f]] += glm::dot(m.positions[t.x] - c, glm::cross(m.positions[t.y] - c, m.positions[t.z] - c));
    }
    for (const double v : volume) EXPECT_GT(v, 0.0) << "trial " << trial;
    for (int c = 0; c < 6; ++c)
      if (!touched[c] && kind[c] == 0) {
        EXPECT_NE(s.face_solid[12 * c], Solids::kNotSolid) << "trial " << trial;
      } else if (kind[c] == 1 && !touched[c]) {
        EXPECT_EQ(s.face_solid[12 * c], Solids::kNotSolid) << "trial " << trial;
      }
  }
}
