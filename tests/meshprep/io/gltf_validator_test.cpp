// Written glTF passes the Khronos glTF-Validator with zero errors.
#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "meshprep/io/mesh_io.h"
#include "projector/image/image.h"
#include "samples/sample_scene.h"
#include "tests/test_util.h"

using namespace meshprep;

namespace {

nlohmann::json validate(const std::string& file) {
  const std::string cmd = "node " PANOPREP_SOURCE_DIR "/tests/tools/validate_gltf.js '" + file + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  EXPECT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  std::size_t n;
  while (p && (n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = p ? pclose(p) : -1;
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (code == 2 || out.empty() || out[0] != '{') {
    ADD_FAILURE() << "the validator did not run (scripts/setup installs it): " << out;
    return {};
  }
  return nlohmann::json::parse(out);
}

void expect_valid(const std::string& file) {
  const nlohmann::json r = validate(file);
  if (r.is_null()) return;
  EXPECT_EQ(r["issues"]["numErrors"].get<int>(), 0) << r["issues"]["messages"].dump(1);
}

Mesh attributed_mesh() {
  Mesh m = testutil::make_grid(3);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    m.uv0.emplace_back(float(i % 4) / 3, float(i / 4) / 3);
    m.normals.emplace_back(0.0f, i == 0 ? 0.0f : 2.0f, 0.0f);  // zero and non-unit: the writer fixes them
    m.colors.emplace_back(1.5f, 0.5f, -0.1f, 1.0f);            // out of range: clamped
  }
  m.materials.resize(2);
  m.materials[0].name = "a";
  m.materials[1].base_color = {0.2f, 0.3f, 0.4f, 0.5f};
  m.materials[1].texture_path = "textures/wall.png";
  m.face_material.assign(m.face_count(), 0);
  m.face_material[3] = 1;
  m.face_material[4] = kNoMaterial;
  return m;
}

}  // namespace

TEST(GltfValidator, CubeGlbAndGltf) {
  testutil::ScratchDir dir;
  for (const char* name : {"cube.glb", "cube.gltf"}) {
    write_mesh(testutil::make_cube(), dir.path(name));
    expect_valid(dir.path(name));
  }
}

TEST(GltfValidator, AllAttributesMaterialsAndTextures) {
  testutil::ScratchDir dir;
  std::filesystem::create_directories(dir.path("textures"));
  // A real PNG, written by OpenImageIO.
  projector::Image img(4, 4, 3, 0.5f);
  projector::write_image(dir.path("textures/wall.png"), img);
  const std::string png = testutil::read_text(dir.path("textures/wall.png"));
  Mesh m = attributed_mesh();
  m.materials[1].texture_path = dir.path("textures/wall.png");
  Mesh embedded = m;
  embedded.materials[1].texture_path.clear();
  embedded.materials[1].texture_data.assign(png.begin(), png.end());
  embedded.materials[1].texture_mime = "image/png";
  for (const char* name : {"a.glb", "a.gltf"}) {
    write_mesh(m, dir.path(std::string("path_") + name));
    expect_valid(dir.path(std::string("path_") + name));
    write_mesh(embedded, dir.path(std::string("embedded_") + name));
    expect_valid(dir.path(std::string("embedded_") + name));
  }
  // And the embedded image survives a round trip.
  const Mesh r = read_mesh(dir.path("embedded_a.glb"));
  ASSERT_EQ(r.materials.size(), 2u);
  EXPECT_EQ(r.materials[1].texture_data.size(), png.size());
}

TEST(GltfValidator, FarFromOrigin) {
  testutil::ScratchDir dir;
  write_mesh(testutil::make_cube(glm::dvec3(5e5, 10, -3e6), 2.0), dir.path("far.glb"));
  expect_valid(dir.path("far.glb"));
}

TEST(GltfValidator, SampleScene) {
  testutil::ScratchDir dir;
  samples::SampleOptions o;
  o.detail = 0.05;
  const samples::SampleScene s = samples::build_sample_scene(o);
  write_mesh(s.mesh, dir.path("plaza.glb"));
  expect_valid(dir.path("plaza.glb"));
}
