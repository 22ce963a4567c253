// Solids: closed, consistently oriented parts with their normals out.
#include "meshprep/solids.h"

#include <gtest/gtest.h>

#include <sstream>

#include "meshprep/stats.h"

#include "test_util.h"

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
