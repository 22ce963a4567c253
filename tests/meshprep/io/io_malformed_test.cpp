// Every malformed file is an InputError naming the file and its problem;
// nothing crashes, hangs or half-loads. One test a problem.
#include <gtest/gtest.h>

#include <cstring>

#include "meshprep/io/mesh_io.h"
#include "tests/test_util.h"

using namespace meshprep;
using testutil::expect_input_error;
using testutil::ScratchDir;
using testutil::write_text;

namespace {

class Malformed : public ::testing::Test {
 protected:
  /// Writes `content` to `name` and expects reading it to fail with `problem`.
  void expect_bad(const std::string& name, const std::string& content, const std::string& problem) {
    const std::string p = dir_.path(name);
    write_text(p, content);
    expect_input_error([&] { read_mesh(p); }, p, problem);
  }
  /// A valid GLB of a cube, for corrupting.
  std::string valid_glb() {
    const std::string p = dir_.path("valid.glb");
    write_mesh(testutil::make_cube(), p);
    return testutil::read_text(p);
  }
  std::string valid_gltf() {
    const std::string p = dir_.path("valid.gltf");
    write_mesh(testutil::make_cube(), p);
    return testutil::read_text(p);
  }
  static std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  }
  ScratchDir dir_;
};

const char* kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

}  // namespace

TEST_F(Malformed, MissingFile) {
  const std::string p = dir_.path("nothere.obj");
  expect_input_error([&] { read_mesh(p); }, p, "no such file");
}

TEST_F(Malformed, UnknownExtension) { expect_bad("m.xyz", "v 0 0 0\n", "unknown mesh extension"); }

TEST_F(Malformed, ObjIndexOutOfRange) { expect_bad("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "vertex 9 of 3"); }
TEST_F(Malformed, ObjIndexZero) { expect_bad("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0"); }
TEST_F(Malformed, ObjNaNPosition) { expect_bad("a.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite"); }
TEST_F(Malformed, ObjInfPosition) { expect_bad("a.obj", "v 0 inf 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite"); }
TEST_F(Malformed, ObjBadNumber) { expect_bad("a.obj", "v 0 0x 0\n", "line 1: bad number"); }
TEST_F(Malformed, ObjFaceTooSmall) { expect_bad("a.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "line 3: face with 2 vertices"); }
TEST_F(Malformed, ObjEmpty) { expect_bad("a.obj", "", "no faces"); }
TEST_F(Malformed, ObjOnlyVertices) { expect_bad("a.obj", "v 0 0 0\nv 1 0 0\n", "no faces"); }

TEST_F(Malformed, PlyIndexOutOfRange) {
  expect_bad("a.ply", std::string(kPlyHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "refers to vertex 7 of 3");
}
TEST_F(Malformed, PlyInfPosition) {
  expect_bad("a.ply", std::string(kPlyHead) + "0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n", "not finite");
}
TEST_F(Malformed, PlyTruncatedAscii) { expect_bad("a.ply", std::string(kPlyHead) + "0 0 0\n1 0 0\n", "truncated"); }
TEST_F(Malformed, PlyTruncatedBinary) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  s += std::string(20, '\0');  // 36 bytes of vertices needed
  expect_bad("a.ply", s, "truncated");
}
TEST_F(Malformed, PlyHugeCount) {
  expect_bad("a.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 999999999999\nproperty float x\nend_header\n",
             "more than the file holds");
}
// Found by fuzzing: list lengths that no integer holds (4e95, NaN, a
// fraction, more items than bytes) reached a float-to-integer cast.
TEST_F(Malformed, PlyListLengthsNoIntegerHolds) {
  const std::string other =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element extra 1\nproperty list uchar int values\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n";
  for (const char* n : {"4e95", "nan", "2.5", "-1", "100000"})
    expect_bad("a.ply", other + n + " 1 2\n3 0 1 2\n", "bad list length in element 'extra'");
  const std::string face =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  for (const char* n : {"4e95", "nan", "2.5"})
    expect_bad("a.ply", face + n + " 0 1 2\n", "face 0 has a bad vertex count");
}
TEST_F(Malformed, PlyNoMagic) { expect_bad("a.ply", "PLX\n", "not a PLY file"); }
TEST_F(Malformed, PlyNoEndHeader) { expect_bad("a.ply", "ply\nformat ascii 1.0\n", "end_header"); }
TEST_F(Malformed, PlyEmpty) { expect_bad("a.ply", "", "not a PLY file"); }

TEST_F(Malformed, OffIndexOutOfRange) { expect_bad("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "index 3"); }
TEST_F(Malformed, OffNaNPosition) { expect_bad("a.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "not finite"); }
TEST_F(Malformed, OffTruncated) { expect_bad("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "ends early"); }
TEST_F(Malformed, OffHugeCount) {
  expect_bad("a.off", "OFF\n100000000 1 0\n", "more vertices or faces than the file holds");
}
TEST_F(Malformed, OffEmpty) { expect_bad("a.off", "", "not an OFF file"); }

TEST_F(Malformed, StlTruncatedBinary) {
  std::string s(84, '\0');
  const std::uint32_t n = 10;
  std::memcpy(&s[80], &n, 4);
  s += std::string(120, '\x01');
  expect_bad("a.stl", s, "claims 10 facets");
}
TEST_F(Malformed, StlNaNVertex) {
  std::string s(84 + 50, '\0');
  const std::uint32_t n = 1;
  std::memcpy(&s[80], &n, 4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&s[84 + 12], &nan, 4);
  expect_bad("a.stl", s, "non-finite");
}
TEST_F(Malformed, StlAsciiBadFacet) {
  expect_bad("a.stl",
             "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
             "facet with 2 vertices");
}
TEST_F(Malformed, StlEmpty) { expect_bad("a.stl", "", "not an STL file"); }

TEST_F(Malformed, GltfIndexOutOfRange) {
  // The cube's first index (0) becomes 200.
  std::string glb = valid_glb();
  // Indices are the last bufferView of the BIN chunk: set the first one.
  const std::size_t n_idx = 36 * 4;
  const std::size_t at = glb.size() - n_idx;
  const std::uint32_t bad = 200;
  std::memcpy(&glb[at], &bad, 4);
  expect_bad("a.glb", glb, "out of range (8 vertices)");
}
TEST_F(Malformed, GltfNaNPosition) {
  std::string glb = valid_glb();
  const std::size_t json_len = *reinterpret_cast<const std::uint32_t*>(&glb[12]);
  const std::size_t bin = 12 + 8 + json_len + 8;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&glb[bin + 4], &nan, 4);
  expect_bad("a.glb", glb, "POSITION 0 is not finite");
}
TEST_F(Malformed, GltfMissingBuffer) {
  expect_bad(
      "a.gltf",
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":96,"uri":"missing.bin"}],"meshes":[],"scenes":[{"nodes":[]}]})",
      "missing.bin");
}
TEST_F(Malformed, GltfNodeCycle) {
  std::string g = valid_gltf();
  g = replace(g, R"("nodes":[{"mesh":0}])", R"("nodes":[{"mesh":0,"children":[1]},{"children":[0]}])");
  expect_bad("a.gltf", g, "node cycle");
}
TEST_F(Malformed, GltfChildOutOfRange) {
  std::string g = replace(valid_gltf(), R"("nodes":[{"mesh":0}])", R"("nodes":[{"mesh":0,"children":[7]}])");
  expect_bad("a.gltf", g, "node 7 does not exist");
}
TEST_F(Malformed, GltfSceneNowhere) {
  expect_bad("a.gltf", replace(valid_gltf(), R"("scene":0)", R"("scene":5)"), "'scene' is 5");
}
TEST_F(Malformed, GltfWrongJsonType) {
  expect_bad("a.gltf", replace(valid_gltf(), R"("scene":0)", R"("scene":"zero")"),
             "wrong JSON type: scene must be a non-negative integer");
}
TEST_F(Malformed, GltfWrongTypeForNodes) {
  expect_bad("a.gltf", replace(valid_gltf(), R"("nodes":[{"mesh":0}])", R"("nodes":{"mesh":0})"),
             "wrong JSON type: nodes must be an array");
}
TEST_F(Malformed, GltfWrongTypeInsideAccessor) {
  expect_bad("a.gltf", replace(valid_gltf(), R"("count":8)", R"("count":"8")"), "accessors[0].count must be");
}
TEST_F(Malformed, GltfMeshIndexOutOfRange) {
  expect_bad("a.gltf", replace(valid_gltf(), R"("nodes":[{"mesh":0}])", R"("nodes":[{"mesh":3}])"), "mesh 3");
}
TEST_F(Malformed, GltfAccessorPastBufferView) {
  expect_bad("a.gltf", replace(valid_gltf(), R"("count":8)", R"("count":9)"), "run past the end of bufferView");
}
TEST_F(Malformed, GltfNotJson) { expect_bad("a.gltf", "{\"asset\": ", "malformed glTF"); }
TEST_F(Malformed, GltfNoMeshes) {
  expect_bad("a.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[]}],"scene":0})", "no faces");
}
TEST_F(Malformed, GlbTruncated) {
  const std::string glb = valid_glb();
  expect_bad("a.glb", glb.substr(0, glb.size() / 2), "truncated");
}
TEST_F(Malformed, GlbBadMagic) {
  std::string glb = valid_glb();
  glb[0] = 'X';
  expect_bad("a.glb", glb, "no 'glTF' magic");
}
TEST_F(Malformed, GlbChunkPastEnd) {
  std::string glb = valid_glb();
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(&glb[12], &huge, 4);
  expect_bad("a.glb", glb, "runs past the end");
}
TEST_F(Malformed, GlbEmpty) { expect_bad("a.glb", "", "truncated"); }
