// Splitting non-manifold vertices, on meshes whose fans are known.
#include <gtest/gtest.h>

#include <sstream>

#include "meshprep/decimate/manifold.h"
#include "meshprep/stats.h"
#include "tests/test_util.h"

using namespace meshprep;
using testutil::make_cube;

namespace {

/// `b` appended to `a`, its vertex `shared_b` replaced by a's `shared_a`.
Mesh join_at_vertex(Mesh a, const Mesh& b, std::uint32_t shared_a, std::uint32_t shared_b) {
  std::vector<std::uint32_t> map(b.positions.size());
  for (std::uint32_t v = 0; v < b.positions.size(); ++v) {
    if (v == shared_b) {
      map[v] = shared_a;
      continue;
    }
    map[v] = static_cast<std::uint32_t>(a.positions.size());
    a.positions.push_back(b.positions[v]);
  }
  for (std::size_t f = 0; f < b.faces.size(); ++f) {
    a.faces.emplace_back(map[b.faces[f].x], map[b.faces[f].y], map[b.faces[f].z]);
    a.face_source.push_back(static_cast<std::uint32_t>(a.face_source.size()));
  }
  return a;
}

}  // namespace

TEST(SplitNonManifold, AManifoldMeshIsLeftAsItIs) {
  Mesh m = testutil::make_grid(6);
  const Mesh before = m;
  const ManifoldSplit s = split_non_manifold_vertices(m);
  EXPECT_EQ(s.vertices_split, 0u);
  EXPECT_EQ(s.vertices_added, 0u);
  EXPECT_EQ(m.positions, before.positions);
  EXPECT_EQ(m.faces, before.faces);
}

TEST(SplitNonManifold, TwoCubesTouchingAtACornerBecomeTwoClosedPieces) {
  // Cube a's corner (1,1,1) is vertex 7; cube b at (1,1,1) has it as vertex 0.
  Mesh m = join_at_vertex(make_cube(), make_cube(glm::dvec3(1.0)), 7, 0);
  m.colors.assign(m.positions.size(), glm::vec4(0.5f));
  m.colors[7] = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
  ASSERT_EQ(count_topology(m.faces, m.vertex_count()).components, 1u);
  const Mesh before = m;
  const ManifoldSplit counted = count_non_manifold_vertices(m);
  EXPECT_EQ(m.faces, before.faces) << "counting changes nothing";
  const ManifoldSplit s = split_non_manifold_vertices(m);
  EXPECT_EQ(counted.vertices_split, s.vertices_split);
  EXPECT_EQ(counted.vertices_added, s.vertices_added);
  EXPECT_EQ(s.vertices_split, 1u);
  EXPECT_EQ(s.vertices_added, 1u);
  std::ostringstream printed;
  printed << s;
  EXPECT_EQ(printed.str(), "ManifoldSplit[1 vertices split, 1 added]");
  ASSERT_EQ(m.vertex_count(), 16u);
  EXPECT_EQ(m.positions[15], glm::dvec3(1.0));
  EXPECT_EQ(m.colors[15], m.colors[7]) << "the copy keeps the vertex's attributes";
  const TopologyCounts t = count_topology(m.faces, m.vertex_count());
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.border_edges, 0u);
  // The first cube (the lowest faces) keeps vertex 7; the second has the copy.
  for (std::size_t f = 0; f < 12; ++f) EXPECT_NE(m.faces[f].x + m.faces[f].y + m.faces[f].z, 0u);
  for (std::size_t f = 12; f < 24; ++f)
    EXPECT_FALSE(m.faces[f].x == 7 || m.faces[f].y == 7 || m.faces[f].z == 7) << "face " << f;
  EXPECT_EQ(split_non_manifold_vertices(m).vertices_split, 0u) << "one fan a vertex after the split";
}

TEST(SplitNonManifold, ThreeFacesOnAnEdgeBecomeThreeSeparateFaces) {
  Mesh m;
  m.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 0, 1}};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // a book of three pages on edge (0, 1)
  m.face_source = {0, 1, 2};
  ASSERT_EQ(count_topology(m.faces, m.vertex_count()).non_manifold_edges, 1u);
  const ManifoldSplit s = split_non_manifold_vertices(m);
  EXPECT_EQ(s.vertices_split, 2u);
  EXPECT_EQ(s.vertices_added, 4u);
  const TopologyCounts t = count_topology(m.faces, m.vertex_count());
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.border_edges, 9u);
  EXPECT_EQ(t.components, 3u);
  EXPECT_EQ(m.face_source, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(SplitNonManifold, AGroundGridWeldedUnderABoxSeparatesFromIt) {
  // A 4 x 4 grid with a closed cube standing on its middle, welded to it at
  // the cube's four bottom corners: each corner has a ground fan and a cube fan.
  Mesh m = testutil::make_grid(4, 4.0);
  const Mesh cube = make_cube(glm::dvec3(1, 0, 1), 2.0);
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (const auto& p : cube.positions) m.positions.push_back(p);
  for (const auto& f : cube.faces) {
    m.faces.push_back(f + glm::uvec3(base));
    m.face_source.push_back(static_cast<std::uint32_t>(m.face_source.size()));
  }
  const std::vector<std::uint32_t> weld = exact_position_weld(m.positions);
  for (auto& f : m.faces) f = glm::uvec3(weld[f.x], weld[f.y], weld[f.z]);
  ASSERT_EQ(count_topology(m.faces, m.vertex_count()).components, 1u);
  const ManifoldSplit s = split_non_manifold_vertices(m);
  EXPECT_EQ(s.vertices_split, 4u);
  EXPECT_EQ(s.vertices_added, 4u);
  EXPECT_EQ(count_topology(m.faces, m.vertex_count()).components, 2u);
}

TEST(SplitNonManifold, RandomSoupsEndWithOneFanAVertexAndNothingElseChanged) {
  testutil::Xorshift rng(99);
  auto rnd = [&](std::uint32_t n) { return rng.below(n); };
  for (int trial = 0; trial < 200; ++trial) {
    // Random triangles over few points: books, bowties, fans joined at
    // vertices, every kind of non-manifold contact.
    Mesh m;
    const std::uint32_t nv = 4 + rnd(12);
    for (std::uint32_t v = 0; v < nv; ++v) m.positions.push_back({rnd(5), rnd(5), rnd(5)});
    const std::uint32_t nf = 1 + rnd(40);
    for (std::uint32_t f = 0; f < nf; ++f) {
      std::uint32_t a = rnd(nv), b = rnd(nv), c = rnd(nv);
      if (a == b || b == c || a == c) continue;
      m.faces.emplace_back(a, b, c);
      m.face_source.push_back(f);
    }
    const Mesh before = m;
    const ManifoldSplit r = split_non_manifold_vertices(m);
    ASSERT_NO_THROW(m.validate());
    ASSERT_EQ(m.vertex_count(), before.vertex_count() + r.vertices_added);
    ASSERT_EQ(m.face_source, before.face_source);
    for (std::size_t f = 0; f < m.face_count(); ++f)
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(m.positions[m.faces[f][k]], before.positions[before.faces[f][k]]) << "trial " << trial;
        ASSERT_TRUE(m.faces[f][k] == before.faces[f][k] || m.faces[f][k] >= before.vertex_count());
      }
    // Afterwards every vertex has one fan, and no edge has three faces
    // unless they also share a fan at both ends.
    EXPECT_EQ(count_non_manifold_vertices(m).vertices_split, 0u) << "trial " << trial;
    EXPECT_LE(count_topology(m.faces, m.vertex_count()).non_manifold_edges,
              count_topology(before.faces, before.vertex_count()).non_manifold_edges);
  }
}

TEST(FacePieces, NumbersPiecesByTheirFirstFaceAndJoinsThemAtWeldedCorners) {
  // Three cubes: the second is unwelded copies of its corners (each face its
  // own vertices), the third shares a corner position with the first.
  meshprep::Mesh m = testutil::make_cube({5, 0, 0});
  meshprep::Mesh loose = testutil::make_cube({0, 0, 0});
  for (auto& f : loose.faces) {
    const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
    for (int k = 0; k < 3; ++k) m.positions.push_back(loose.positions[f[k]]);
    m.faces.emplace_back(base, base + 1, base + 2);
  }
  m.append(testutil::make_cube({6, 1, 1}), glm::dmat4(1.0), 0);  // touches the first at (6, 1, 1)
  std::size_t n = 0;
  const std::vector<std::uint32_t> raw = face_pieces(m.faces, m.vertex_count(), {}, &n);
  EXPECT_EQ(n, 2u + 12u);  // by index: the loose cube is twelve pieces, the touching ones are apart
  for (std::size_t f = 0; f < 12; ++f) EXPECT_EQ(raw[f], 0u);
  EXPECT_EQ(raw[12], 1u);
  EXPECT_EQ(raw[23], 12u);
  EXPECT_EQ(raw[24], 13u);
  const std::vector<std::uint32_t> welded =
      face_pieces(m.faces, m.vertex_count(), exact_position_weld(m.positions), &n);
  EXPECT_EQ(n, 2u);  // welded: the loose cube is one, and the corner joins the other two
  for (std::size_t f = 0; f < m.face_count(); ++f) EXPECT_EQ(welded[f], f >= 12 && f < 24 ? 1u : 0u) << f;
}
