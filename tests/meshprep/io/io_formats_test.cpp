// What each reader makes of the features of its format (files built in code).
#include <gtest/gtest.h>

#include <cstring>

#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "tests/test_util.h"

using namespace meshprep;
using testutil::ScratchDir;
using testutil::write_text;

namespace {

/// A .gltf with the given JSON pieces and an embedded buffer of `bin`.
std::string gltf_with(const std::string& bin, const std::string& body) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (std::size_t i = 0; i < bin.size(); i += 3) {
    std::uint32_t v = std::uint8_t(bin[i]) << 16;
    if (i + 1 < bin.size()) v |= std::uint8_t(bin[i + 1]) << 8;
    if (i + 2 < bin.size()) v |= std::uint8_t(bin[i + 2]);
    b64 += t[v >> 18];
    b64 += t[(v >> 12) & 63];
    b64 += i + 1 < bin.size() ? t[(v >> 6) & 63] : '=';
    b64 += i + 2 < bin.size() ? t[v & 63] : '=';
  }
  return R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":)" + std::to_string(bin.size()) +
         R"(,"uri":"data:application/octet-stream;base64,)" + b64 + "\"}]," + body + "}";
}

std::string floats(std::initializer_list<float> v) {
  std::string s(v.size() * 4, '\0');
  std::memcpy(s.data(), v.begin(), s.size());
  return s;
}
std::string u16s(std::initializer_list<std::uint16_t> v) {
  std::string s(v.size() * 2, '\0');
  std::memcpy(s.data(), v.begin(), s.size());
  return s;
}

// Four vertices of a unit quad in the XY plane, then 4 indices (padded to 4 bytes).
const std::string kQuad = floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
const std::string kQuadViews =
    R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":8}],)"
    R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
    R"({"bufferView":1,"componentType":5123,"count":4,"type":"SCALAR"}])";

Mesh read_gltf_text(const ScratchDir& dir, const std::string& text, Diagnostics* d = nullptr) {
  const std::string p = dir.path("t.gltf");
  write_text(p, text);
  return read_mesh(p, d);
}

}  // namespace

TEST(GltfRead, StripsAndFansAreTriangulated) {
  ScratchDir dir;
  const std::string bin = kQuad + u16s({0, 1, 3, 2});
  for (int mode : {5, 6}) {
    const Mesh m = read_gltf_text(
        dir,
        gltf_with(bin, kQuadViews + R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":)" +
                           std::to_string(mode) + R"(}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0)"));
    EXPECT_EQ(m.face_count(), 2u) << "mode " << mode;
    // Both triangles face +Z (the strip's odd triangle is re-ordered).
    if (mode == 5)
      for (const auto& f : m.faces) {
        const glm::dvec3 n = glm::cross(m.positions[f.y] - m.positions[f.x], m.positions[f.z] - m.positions[f.x]);
        EXPECT_GT(n.z, 0.0);
      }
  }
}

TEST(GltfRead, PointsAndLinesAreSkippedWithAWarning) {
  ScratchDir dir;
  const std::string bin = kQuad + u16s({0, 1, 2, 3});
  Diagnostics d;
  const Mesh m = read_gltf_text(
      dir,
      gltf_with(
          bin,
          kQuadViews +
              R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":1},)"
              R"({"attributes":{"POSITION":0},"indices":1,"mode":6}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])"),
      &d);
  EXPECT_EQ(m.face_count(), 2u);
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings.back().find("skipped 1 point/line"), std::string::npos);
}

TEST(GltfRead, NodeTransformsAndInstancesApply) {
  ScratchDir dir;
  const std::string bin = kQuad + u16s({0, 1, 2, 0, 2, 3});
  const std::string views =
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":12}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
      R"({"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}])";
  // Parent translates by (10,0,0); two children instance the mesh, one
  // scaled by 2, one mirrored in x (winding must flip back).
  const Mesh m = read_gltf_text(
      dir,
      gltf_with(
          bin, views +
                   R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
                   R"("nodes":[{"translation":[10,0,0],"children":[1,2]},{"mesh":0,"scale":[2,2,2]},)"
                   R"({"mesh":0,"matrix":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]}],"scenes":[{"nodes":[0]}],"scene":0)"));
  ASSERT_EQ(m.face_count(), 4u);
  const Box3 b = m.bounds();
  EXPECT_DOUBLE_EQ(b.min.x, 9.0);
  EXPECT_DOUBLE_EQ(b.max.x, 12.0);
  EXPECT_DOUBLE_EQ(b.max.z, 5.0);
  for (const auto& f : m.faces) {
    const glm::dvec3 n = glm::cross(m.positions[f.y] - m.positions[f.x], m.positions[f.z] - m.positions[f.x]);
    EXPECT_GT(n.z, 0.0) << "a mirrored instance must keep facing +Z";
  }
  // Face sources count instance faces in order, each once.
  for (std::size_t f = 0; f < m.face_count(); ++f) EXPECT_EQ(m.face_source[f], f);
}

TEST(GltfRead, KhrTextureTransformIsIgnoredWithAWarning) {
  ScratchDir dir;
  const std::string bin = kQuad + u16s({0, 1, 2, 3});
  Diagnostics d;
  const Mesh m = read_gltf_text(
      dir,
      gltf_with(
          bin,
          kQuadViews +
              R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":6,"material":0}]}],)"
              R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,1],"baseColorTexture":{"index":0,)"
              R"("extensions":{"KHR_texture_transform":{"scale":[2,2]}}}}}],"textures":[{"source":0}],"images":[{"uri":"tex.png"}],)"
              R"("extensionsUsed":["KHR_texture_transform"],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])"),
      &d);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_FLOAT_EQ(m.materials[0].base_color.g, 0.25f);
  EXPECT_NE(m.materials[0].texture_path.find("tex.png"), std::string::npos);
  bool warned = false;
  for (const auto& w : d.warnings) warned = warned || w.find("KHR_texture_transform ignored") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(ObjRead, PolygonsNegativeIndicesAndTuples) {
  ScratchDir dir;
  write_text(dir.path("p.obj"),
             "# a pentagon and a quad with relative indices\n"
             "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\n"
             "f 1/1 2/2 3/3 4/1 5/2\n"
             "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
             "f -4 -3 -2 -1\n"
             "l 1 2\n");
  Diagnostics d;
  const Mesh m = read_mesh(dir.path("p.obj"), &d);
  EXPECT_EQ(m.face_count(), 5u);  // 3 + 2
  EXPECT_EQ(m.face_source[0], 0u);
  EXPECT_EQ(m.face_source[2], 0u);
  EXPECT_EQ(m.face_source[3], 1u);
  EXPECT_TRUE(m.has_uv0());
  ASSERT_FALSE(d.warnings.empty());
}

TEST(ObjRead, NonManifoldFacesAreKept) {
  // Three triangles on one edge, and a triangle repeated: all are faces.
  ScratchDir dir;
  write_text(dir.path("nm.obj"),
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
             "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 1 2 3\n");
  const Mesh m = read_mesh(dir.path("nm.obj"));
  EXPECT_EQ(m.face_count(), 4u);
  EXPECT_EQ(compute_stats(m).as_indexed.non_manifold_edges, 1u);
}

TEST(PlyRead, AsciiBigEndianAndExtraElements) {
  ScratchDir dir;
  write_text(
      dir.path("a.ply"),
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int "
      "vertex2\n"
      "end_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 255\n4 0 1 2 3\n0 1\n");
  const Mesh a = read_mesh(dir.path("a.ply"));
  EXPECT_EQ(a.face_count(), 2u);
  EXPECT_FLOAT_EQ(a.colors[1].g, 1.0f);

  std::string be =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put_be = [&](const void* p, int n) {
    for (int i = n - 1; i >= 0; --i) be.push_back(static_cast<const char*>(p)[i]);
  };
  const double xyz[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0.125};
  for (double v : xyz) put_be(&v, 8);
  be.push_back(3);
  for (std::uint32_t i : {0u, 1u, 2u}) put_be(&i, 4);
  write_text(dir.path("b.ply"), be);
  const Mesh b = read_mesh(dir.path("b.ply"));
  ASSERT_EQ(b.face_count(), 1u);
  EXPECT_EQ(b.positions[2], glm::dvec3(0, 3, 0.125));
}

TEST(OffRead, VariantsAndComments) {
  ScratchDir dir;
  write_text(dir.path("c.off"),
             "COFF\n# comment\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n"
             "0 1 0 1 1 1 1\n3 0 1 2 1 0 0\n3 0 2 3\n");
  const Mesh m = read_mesh(dir.path("c.off"));
  EXPECT_EQ(m.face_count(), 2u);
  EXPECT_FLOAT_EQ(m.colors[0].r, 1.0f);
  write_text(dir.path("q.off"), "OFF 4 1 0 0 0 0 1 0 0 1 1 0 0 1 0 4 0 1 2 3\n");
  EXPECT_EQ(read_mesh(dir.path("q.off")).face_count(), 2u);
}

TEST(StlRead, AsciiAndBinaryAgree) {
  ScratchDir dir;
  write_text(dir.path("a.stl"),
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
             "endloop\nendfacet\nendsolid t\n");
  const Mesh a = read_mesh(dir.path("a.stl"));
  write_mesh(a, dir.path("b.stl"));
  const Mesh b = read_mesh(dir.path("b.stl"));
  ASSERT_EQ(a.face_count(), 1u);
  EXPECT_EQ(a.positions, b.positions);
  // A binary STL whose header starts with "solid" is still binary.
  std::string bin = testutil::read_text(dir.path("b.stl"));
  std::memcpy(bin.data(), "solid binary", 12);
  write_text(dir.path("c.stl"), bin);
  EXPECT_EQ(read_mesh(dir.path("c.stl")).positions, a.positions);
}

TEST(Stats, CubeTopology) {
  const MeshStats s = compute_stats(testutil::make_cube());
  EXPECT_EQ(s.faces, 12u);
  EXPECT_EQ(s.as_indexed.components, 1u);
  EXPECT_EQ(s.as_indexed.border_edges, 0u);
  EXPECT_EQ(s.as_indexed.non_manifold_edges, 0u);
  EXPECT_EQ(s.degenerate_faces, 0u);
}

TEST(Stats, UnweldedSeamsShowAsBordersUntilWelded) {
  // Two grids side by side with duplicated seam vertices.
  Mesh a = testutil::make_grid(2), b = testutil::make_grid(2);
  glm::dmat4 shift(1.0);
  shift[3] = glm::dvec4(1, 0, 0, 1);
  a.append(b, shift, 8);
  const MeshStats s = compute_stats(a);
  EXPECT_EQ(s.as_indexed.components, 2u);
  EXPECT_EQ(s.as_indexed.border_edges, 16u);
  EXPECT_EQ(s.welded.components, 1u);
  EXPECT_EQ(s.welded.border_edges, 12u);
  EXPECT_EQ(s.welded.vertices, 15u);
}

TEST(Stats, DegenerateFacesAreCounted) {
  Mesh m = testutil::make_cube();
  m.positions.push_back({2, 0, 0});
  m.faces.emplace_back(0, 1, 8);  // collinear: zero area
  m.faces.emplace_back(2, 2, 3);  // repeated vertex
  m.face_source.push_back(12);
  m.face_source.push_back(13);
  EXPECT_EQ(compute_stats(m).degenerate_faces, 2u);
}
