// Spatial order: the same surface, renumbered so that near is near in memory.
#include "meshprep/decimate/spatial_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "meshprep/decimate.h"
#include "meshprep/stats.h"
#include "tests/test_util.h"

using namespace meshprep;

namespace {

/// `m` with its vertices and faces in a random order (the same surface).
Mesh shuffled(const Mesh& m, std::uint32_t seed) {
  std::mt19937 rng(seed);
  SpatialOrder o;
  o.old_vertex.resize(m.vertex_count());
  o.old_face.resize(m.face_count());
  std::iota(o.old_vertex.begin(), o.old_vertex.end(), 0u);
  std::iota(o.old_face.begin(), o.old_face.end(), 0u);
  std::shuffle(o.old_vertex.begin(), o.old_vertex.end(), rng);
  std::shuffle(o.old_face.begin(), o.old_face.end(), rng);
  Mesh s = m;
  apply_order(s, o);
  return s;
}

/// Each face by its source: its corners' positions, rotated to start at the
/// smallest (winding kept).
std::map<std::uint32_t, std::array<glm::dvec3, 3>> faces_by_source(const Mesh& m) {
  auto less = [](const glm::dvec3& a, const glm::dvec3& b) {
    return std::lexicographical_compare(&a.x, &a.x + 3, &b.x, &b.x + 3);
  };
  std::map<std::uint32_t, std::array<glm::dvec3, 3>> out;
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    std::array<glm::dvec3, 3> c = {m.positions[m.faces[f].x], m.positions[m.faces[f].y], m.positions[m.faces[f].z]};
    const int k = int(std::min_element(c.begin(), c.end(), less) - c.begin());
    std::rotate(c.begin(), c.begin() + k, c.end());
    out[m.face_source[f]] = c;
  }
  return out;
}

/// A bumpy sphere: 80k vertices, many blocks of 16384.
Mesh bumpy_sphere() {
  Mesh m = testutil::make_sphere(400, 200, 1.0);
  for (auto& p : m.positions) p *= 1.0 + 0.02 * std::sin(7 * p.x) * std::cos(5 * p.y + 3 * p.z);
  return m;
}

TEST(SpatialOrder, KeepsEveryFaceWithItsSourceAndWindingAndTheVertexAttributes) {
  Mesh m = shuffled(testutil::make_grid(60, 10.0), 3);
  m.colors.resize(m.vertex_count());
  for (std::size_t i = 0; i < m.vertex_count(); ++i)
    m.colors[i] = glm::vec4(float(m.positions[i].x), float(m.positions[i].z), 0.5f, 1.0f);  // a function of position
  m.materials.resize(2);
  m.face_material.resize(m.face_count());
  for (std::size_t f = 0; f < m.face_count(); ++f) m.face_material[f] = m.face_source[f] % 2;
  const auto before = faces_by_source(m);
  const SpatialOrder o = sort_spatially(m);
  m.validate();
  EXPECT_EQ(faces_by_source(m), before);
  ASSERT_EQ(o.old_vertex.size(), m.vertex_count());
  ASSERT_EQ(o.old_face.size(), m.face_count());
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_EQ(m.colors[i].x, float(m.positions[i].x)) << i;
    EXPECT_EQ(m.colors[i].y, float(m.positions[i].z)) << i;
  }
  for (std::size_t f = 0; f < m.face_count(); ++f) EXPECT_EQ(m.face_material[f], m.face_source[f] % 2) << f;
  // Permutations: each old index once.
  std::vector<std::uint32_t> v = o.old_vertex, f = o.old_face;
  std::sort(v.begin(), v.end()), std::sort(f.begin(), f.end());
  for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], i);
  for (std::size_t i = 0; i < f.size(); ++i) ASSERT_EQ(f[i], i);
}

TEST(SpatialOrder, PutsNearVerticesNearInMemoryWhateverTheFileOrder) {
  // A 200 x 200 grid (40k vertices) shuffled: nearly every face spans
  // blocks of 1024 vertices; in Morton order few do (a block is a patch of
  // about 32 x 32 vertices, and only the faces along its edge cross: 8 %).
  Mesh m = shuffled(testutil::make_grid(200, 1.0), 11);
  EXPECT_GT(spanning_faces(m, 1024), 0.95);
  sort_spatially(m);
  EXPECT_LT(spanning_faces(m, 1024), 0.15);
  // The faces follow their lowest vertex.
  for (std::size_t f = 1; f < m.face_count(); ++f) {
    const auto lo = [&](std::size_t g) { return std::min({m.faces[g].x, m.faces[g].y, m.faces[g].z}); };
    ASSERT_LE(lo(f - 1), lo(f)) << f;
  }
}

TEST(SpatialOrder, SpanningFacesCountsFacesAcrossBlocks) {
  Mesh m;
  m.positions.assign(6, glm::dvec3(0.0));
  for (int i = 0; i < 6; ++i) m.positions[i] = glm::dvec3(i, i * i, 0);
  m.faces = {{0, 1, 2}, {0, 1, 3}, {3, 4, 5}, {2, 3, 4}};  // blocks of 2: {0,1} {2,3} {4,5}
  m.face_source = {0, 1, 2, 3};
  EXPECT_DOUBLE_EQ(spanning_faces(m, 2), 1.0);
  EXPECT_DOUBLE_EQ(spanning_faces(m, 4), 0.5);  // {0-3} {4,5}: the first two lie in one block
  EXPECT_DOUBLE_EQ(spanning_faces(m, 6), 0.0);
  EXPECT_DOUBLE_EQ(spanning_faces(Mesh{}, 2), 0.0);
}

TEST(SpatialOrder, AMeshAtOnePointOrWithoutExtentInAnAxisSortsWithoutHarm) {
  Mesh flat = testutil::make_grid(8, 1.0);  // y = 0 everywhere: no extent in y
  const auto before = faces_by_source(flat);
  sort_spatially(flat);
  EXPECT_EQ(faces_by_source(flat), before);
  Mesh point = testutil::make_grid(3, 1.0);
  for (auto& p : point.positions) p = glm::dvec3(5.0, -2.0, 1e6);
  sort_spatially(point);
  point.validate();
  Mesh empty;
  const SpatialOrder o = sort_spatially(empty);
  EXPECT_TRUE(o.old_vertex.empty());
}

TEST(Decimate, AShuffledMeshIsPutInSpatialOrderFirstAndDecimatesAsWell) {
  const Mesh base = bumpy_sphere();
  DecimateOptions o;
  o.target_faces = 3000;
  Mesh ordered = base, mixed = shuffled(base, 5);
  const DecimateResult ro = decimate(ordered, o), rm = decimate(mixed, o);
  EXPECT_FALSE(ro.sorted_spatially);
  EXPECT_LT(ro.spanning_faces, 0.1);
  EXPECT_TRUE(rm.sorted_spatially);
  EXPECT_GT(rm.spanning_faces, 0.9);
  EXPECT_LE(mixed.face_count(), o.target_faces);
  EXPECT_GT(mixed.face_count(), o.target_faces * 9 / 10);
  // Equally good: the same error within a quarter, closed and one piece.
  EXPECT_LT(rm.max_error_deg, 1.25 * ro.max_error_deg);
  EXPECT_GT(rm.max_error_deg, 0.8 * ro.max_error_deg);
  const MeshStats s = compute_stats(mixed);
  EXPECT_EQ(s.as_indexed.border_edges, 0u);
  EXPECT_EQ(s.as_indexed.non_manifold_edges, 0u);
  EXPECT_EQ(s.as_indexed.components, 1u);
  // Provenance still lists every input face once.
  std::vector<std::uint32_t> src = rm.sources;
  std::sort(src.begin(), src.end());
  ASSERT_EQ(src.size(), base.face_count());
  for (std::size_t i = 0; i < src.size(); ++i) ASSERT_EQ(src[i], i);
}

}  // namespace
