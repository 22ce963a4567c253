// Read -> write -> read keeps counts and positions exactly, in every format.
#include <gtest/gtest.h>

#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "tests/test_util.h"

using namespace meshprep;
using testutil::ScratchDir;

namespace {

/// A mesh with everything the model holds: two materials, UVs, normals,
/// colours, positions that need double precision.
Mesh rich_mesh() {
  Mesh m = testutil::make_grid(6, 2.0);
  for (auto& p : m.positions) p.y = 0.1 * std::sin(3 * p.x) * std::cos(2 * p.z) + 1.0 / 3.0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    m.uv0.emplace_back(float(m.positions[i].x / 2), float(m.positions[i].z / 2));
    m.normals.emplace_back(0.0f, 1.0f, 0.0f);
    m.colors.emplace_back(float(i % 7) / 7.0f, 0.5f, 0.25f, 1.0f);
  }
  m.materials.resize(2);
  m.materials[0].name = "red";
  m.materials[0].base_color = {0.8f, 0.1f, 0.1f, 1.0f};
  m.materials[1].name = "blue";
  m.materials[1].base_color = {0.1f, 0.1f, 0.8f, 1.0f};
  for (std::size_t f = 0; f < m.face_count(); ++f) m.face_material.push_back(f < m.face_count() / 2 ? 0 : 1);
  return m;
}

void expect_same_geometry(const Mesh& a, const Mesh& b, bool exact_vertex_order = true) {
  ASSERT_EQ(a.face_count(), b.face_count());
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  if (!exact_vertex_order) return;
  for (std::size_t i = 0; i < a.vertex_count(); ++i) ASSERT_EQ(a.positions[i], b.positions[i]) << "vertex " << i;
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    // Corners of a face may be rotated, never reordered.
    const glm::uvec3 x = a.faces[f], y = b.faces[f];
    const bool same = x == y || x == glm::uvec3(y.y, y.z, y.x) || x == glm::uvec3(y.z, y.x, y.y);
    ASSERT_TRUE(same) << "face " << f;
  }
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(RoundTrip, WriteReadWriteReadIsExact) {
  ScratchDir dir;
  const std::string ext = GetParam();
  Mesh m = rich_mesh();
  // STL stores float triangles without shared vertices: start from what STL holds.
  if (ext == "stl" || ext == "glb" || ext == "gltf")
    for (auto& p : m.positions) p = glm::dvec3(glm::vec3(p));
  const std::string a = dir.path("a." + ext), b = dir.path("b." + ext);
  write_mesh(m, a);
  const Mesh r1 = read_mesh(a);
  write_mesh(r1, b);
  const Mesh r2 = read_mesh(b);
  expect_same_geometry(r1, r2);
  if (ext != "stl") expect_same_geometry(m, r1);
  EXPECT_EQ(r1.face_count(), m.face_count());
  EXPECT_EQ(testutil::count_temporaries(dir.dir()), 0);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTrip, ::testing::Values("glb", "gltf", "obj", "ply", "off", "stl"));

TEST(RoundTripAttributes, GltfKeepsMaterialsUvsColours) {
  ScratchDir dir;
  Mesh m = rich_mesh();
  for (auto& p : m.positions) p = glm::dvec3(glm::vec3(p));
  write_mesh(m, dir.path("m.glb"));
  const Mesh r = read_mesh(dir.path("m.glb"));
  ASSERT_EQ(r.materials.size(), 2u);
  EXPECT_EQ(r.materials[1].name, "blue");
  EXPECT_FLOAT_EQ(r.materials[0].base_color.r, 0.8f);
  ASSERT_TRUE(r.has_face_materials());
  EXPECT_EQ(r.face_material.front(), 0u);
  EXPECT_EQ(r.face_material.back(), 1u);
  ASSERT_TRUE(r.has_uv0() && r.has_colors() && r.has_normals());
  EXPECT_EQ(r.uv0[5], m.uv0[5]);
  EXPECT_EQ(r.colors[5], m.colors[5]);
}

TEST(RoundTripAttributes, ObjKeepsMaterialsThroughMtl) {
  ScratchDir dir;
  const Mesh m = rich_mesh();
  write_mesh(m, dir.path("m.obj"));
  EXPECT_TRUE(std::filesystem::exists(dir.path("m.mtl")));
  const Mesh r = read_mesh(dir.path("m.obj"));
  ASSERT_EQ(r.materials.size(), 2u);
  EXPECT_EQ(r.materials[0].name, "red");
  EXPECT_FLOAT_EQ(r.materials[1].base_color.b, 0.8f);
  EXPECT_EQ(r.face_material.back(), 1u);
  EXPECT_EQ(r.colors[3], m.colors[3]);
}

TEST(RoundTripPrecision, FarFromOriginGltfKeepsMillimetres) {
  // A georeferenced scene: float32 alone would round 1e6 m to 6 cm steps.
  ScratchDir dir;
  Mesh m = testutil::make_cube(glm::dvec3(612345.123, 12.5, 5123456.789), 0.01);
  write_mesh(m, dir.path("far.glb"));
  const Mesh r = read_mesh(dir.path("far.glb"));
  for (std::size_t i = 0; i < m.vertex_count(); ++i)
    EXPECT_LT(glm::length(r.positions[i] - m.positions[i]), 1e-3) << "vertex " << i;
}

TEST(RoundTripPrecision, ObjAndPlyKeepDoublesExactly) {
  ScratchDir dir;
  Mesh m = testutil::make_cube(glm::dvec3(612345.1234567, 0.1, -5123456.7891011), 0.013);
  for (const char* ext : {"obj", "ply", "off"}) {
    const std::string p = dir.path(std::string("far.") + ext);
    write_mesh(m, p);
    const Mesh r = read_mesh(p);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) ASSERT_EQ(r.positions[i], m.positions[i]) << ext << " " << i;
  }
}

TEST(WriteMesh, UnknownExtensionIsAnInputError) {
  ScratchDir dir;
  const std::string p = dir.path("m.fbx");
  testutil::expect_input_error([&] { write_mesh(testutil::make_cube(), p); }, p, "unknown mesh extension");
}

TEST(WriteMesh, UnwritableFolderLeavesNothing) {
  ScratchDir dir;
  const std::string p = dir.path("missing/sub/m.glb");
  testutil::expect_input_error([&] { write_mesh(testutil::make_cube(), p); }, p, "cannot write");
  EXPECT_EQ(testutil::count_temporaries(dir.dir()), 0);
}

TEST(WriteMesh, ReplacesAnOldFileWhole) {
  ScratchDir dir;
  const std::string p = dir.path("m.obj");
  testutil::write_text(p, "old contents");
  write_mesh(testutil::make_cube(), p);
  EXPECT_EQ(read_mesh(p).face_count(), 12u);
  EXPECT_EQ(testutil::count_temporaries(dir.dir()), 0);
}
