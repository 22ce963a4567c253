// Face counts of real files no one here wrote (Debian's assimp-testmodels),
// against counts computed independently of panoprep's readers: documented
// counts, OFF/STL headers, and glTF index accessors summed over the scene.
// Skips when the package is absent.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "meshprep/io/mesh_io.h"
#include "tests/test_util.h"

using namespace meshprep;

namespace {

const std::string kModels = "/usr/share/assimp/models/";

bool have(const std::string& rel) { return std::filesystem::exists(kModels + rel); }

/// Triangles instanced by the default scene, from the JSON alone: for each
/// node reached, each triangle-list primitive adds count/3 (strips and fans
/// count - 2).
std::size_t gltf_triangles_from_json(const nlohmann::json& j) {
  std::size_t total = 0;
  std::function<void(int)> visit = [&](int n) {
    const auto& node = j["nodes"][n];
    if (node.contains("mesh")) {
      for (const auto& prim : j["meshes"][node["mesh"].get<int>()]["primitives"]) {
        const int mode = prim.value("mode", 4);
        const std::size_t count =
            prim.contains("indices")
                ? j["accessors"][prim["indices"].get<int>()]["count"].get<std::size_t>()
                : j["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"].get<std::size_t>();
        if (mode == 4) total += count / 3;
        if ((mode == 5 || mode == 6) && count >= 3) total += count - 2;
      }
    }
    if (node.contains("children"))
      for (const auto& c : node["children"]) visit(c.get<int>());
  };
  for (const auto& r : j["scenes"][j.value("scene", 0)]["nodes"]) visit(r.get<int>());
  return total;
}

nlohmann::json glb_json(const std::string& path) {
  const std::string b = testutil::read_text(path);
  std::uint32_t len;
  std::memcpy(&len, b.data() + 12, 4);
  return nlohmann::json::parse(b.substr(20, len));
}

}  // namespace

TEST(RealFiles, GltfAssetGeneratorPrimitiveModes) {
  // The glTF-Asset-Generator README: models 04-06 and 11-15 are one quad
  // (2 triangles) as a strip, fan or list; 00-03 and 07-10 points and lines.
  const std::string dir = "glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/";
  if (!have(dir)) GTEST_SKIP() << "assimp-testmodels is not installed";
  for (int i : {4, 5, 6, 11, 12, 13, 14, 15}) {
    char name[64];
    std::snprintf(name, sizeof name, "Mesh_PrimitiveMode_%02d.gltf", i);
    EXPECT_EQ(read_mesh(kModels + dir + name).face_count(), 2u) << name;
  }
  for (int i : {0, 1, 2, 3, 7, 8, 9, 10}) {
    char name[64];
    std::snprintf(name, sizeof name, "Mesh_PrimitiveMode_%02d.gltf", i);
    testutil::expect_input_error([&] { read_mesh(kModels + dir + name); }, kModels + dir + name, "skipped");
  }
}

TEST(RealFiles, GltfSamplesMatchTheirIndexAccessors) {
  for (const char* rel :
       {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
        "glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
    if (!have(rel)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const std::string p = kModels + rel;
    const nlohmann::json j =
        p.substr(p.size() - 4) == ".glb" ? glb_json(p) : nlohmann::json::parse(testutil::read_text(p));
    EXPECT_EQ(read_mesh(p).face_count(), gltf_triangles_from_json(j)) << rel;
  }
  // BoxTextured is the 12-triangle textured cube of the Khronos samples.
  EXPECT_EQ(read_mesh(kModels + "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb").face_count(), 12u);
}

TEST(RealFiles, OffAndPlyAndStl) {
  if (!have("OFF/Cube.off")) GTEST_SKIP() << "assimp-testmodels is not installed";
  // OFF: header "V F E", every face a triangle or polygon: sum of (n - 2).
  for (const char* rel : {"OFF/Cube.off", "OFF/Wuson.off"}) {
    std::istringstream in(testutil::read_text(kModels + rel));
    std::string magic;
    std::size_t nv, nf, ne;
    in >> magic >> nv >> nf >> ne;
    double x;
    for (std::size_t i = 0; i < nv * 3; ++i) in >> x;
    std::size_t tris = 0;
    std::string line;
    std::getline(in, line);
    for (std::size_t f = 0; f < nf && std::getline(in, line); ++f) {
      std::istringstream ls(line);
      std::size_t n;
      ls >> n;
      tris += n - 2;
    }
    EXPECT_EQ(read_mesh(kModels + rel).face_count(), tris) << rel;
  }
  // Binary STL: the facet count is in the header.
  for (const char* rel : {"STL/Spider_binary.stl", "STL/Wuson.stl"}) {
    const std::string b = testutil::read_text(kModels + rel);
    std::uint32_t n;
    std::memcpy(&n, b.data() + 80, 4);
    if (84 + std::size_t(n) * 50 != b.size()) continue;  // an ASCII one
    EXPECT_EQ(read_mesh(kModels + rel).face_count(), n) << rel;
  }
  // ASCII and binary spiders are the same model.
  EXPECT_EQ(read_mesh(kModels + "STL/Spider_ascii.stl").face_count(),
            read_mesh(kModels + "STL/Spider_binary.stl").face_count());
  // PLY: the header's face count, all triangles in these files.
  EXPECT_EQ(read_mesh(kModels + "PLY/cube_binary.ply").face_count(), 12u);
  EXPECT_EQ(read_mesh(kModels + "PLY/Wuson.ply").face_count(), read_mesh(kModels + "OFF/Wuson.off").face_count());
}

TEST(RealFiles, KnownBrokenFilesAreInputErrors) {
  if (!have("glTF2/IndexOutOfRange/IndexOutOfRange.gltf")) GTEST_SKIP() << "assimp-testmodels is not installed";
  const std::pair<const char*, const char*> bad[] = {
      {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "out of range"},
      {"glTF2/RecursiveNodes/RecursiveNodes.gltf", "node cycle"},
      {"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "not finite"},
      {"glTF2/MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
      {"invalid/OutOfMemory.off", "more vertices or faces"},
      {"OFF/invalid.off", "face"},
  };
  for (const auto& [rel, problem] : bad)
    testutil::expect_input_error([&] { read_mesh(kModels + rel); }, kModels + rel, problem);
}

TEST(RealFiles, GltfWrongTypesFailWhereTheGeometryDependsOnThemAndWarnElsewhere) {
  const std::string dir = kModels + "glTF2/wrongTypes/";
  if (!have("glTF2/wrongTypes/badNumber.gltf")) GTEST_SKIP() << "assimp-testmodels is not installed";
  // Fields panoprep reads: the file is refused, the field named.
  const std::pair<const char*, const char*> refused[] = {
      {"badArray.gltf", "meshes[0].primitives must be an array"},
      {"badObject.gltf", "materials[0].pbrMetallicRoughness must be an object"},
      {"badUint.gltf", "materials[0].pbrMetallicRoughness.baseColorTexture.index must be a non-negative integer"},
  };
  for (const auto& [file, problem] : refused)
    testutil::expect_input_error([&] { read_mesh(dir + file); }, dir + file, problem);
  const std::string scene = kModels + "glTF2/SchemaFailures/sceneWrongType.gltf";
  testutil::expect_input_error([&] { read_mesh(scene); }, scene, "scene must be a non-negative integer");
  // Fields it ignores: the mesh loads, a warning names the JSON path.
  const std::pair<const char*, const char*> warned[] = {
      {"badNumber.gltf", "ignored field of the wrong JSON type: materials[0].normalTexture.scale must be a number"},
      {"badString.gltf", "ignored field of the wrong JSON type: scenes[0].name must be a string"},
      {"badExtension.gltf",
       "ignored field of the wrong JSON type: "
       "materials[0].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform must be an object"},
  };
  const Mesh box = read_mesh(kModels + "glTF2/BoxTextured-glTF/BoxTextured.gltf");
  for (const auto& [file, says] : warned) {
    Diagnostics d;
    const Mesh m = read_mesh(dir + file, &d);
    EXPECT_EQ(m.face_count(), box.face_count()) << file;
    bool found = false;
    for (const std::string& w : d.warnings) found |= w == dir + file + ": " + says;
    EXPECT_TRUE(found) << file << ": " << testing::PrintToString(d.warnings);
  }
  // The well-formed original has none of them.
  Diagnostics clean;
  read_mesh(kModels + "glTF2/BoxTextured-glTF/BoxTextured.gltf", &clean);
  for (const std::string& w : clean.warnings) EXPECT_EQ(w.find("wrong JSON type"), std::string::npos) << w;
}

TEST(RealFiles, FilesCutShortAreInputErrorsNamingWhatIsMissing) {
  if (!have("OFF/Wuson.off")) GTEST_SKIP() << "assimp-testmodels is not installed";
  testutil::ScratchDir dir;
  // Each file cut to 60 % of its bytes: its header promises more than is there.
  const std::pair<const char*, const char*> cut[] = {
      {"OFF/Wuson.off", "ends early"},
      {"PLY/Wuson.ply", "truncated"},
      {"PLY/cube_binary.ply", "truncated"},
      {"STL/Spider_binary.stl", "claims 1368 facets (68484 bytes) but the file has 41090 bytes"},
      {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", "truncated"},
  };
  for (const auto& [rel, problem] : cut) {
    const std::string bytes = testutil::read_text(kModels + rel);
    const std::string path = dir.path(std::filesystem::path(rel).filename().string());
    testutil::write_text(path, bytes.substr(0, bytes.size() * 6 / 10));
    testutil::expect_input_error([&] { read_mesh(path); }, path, problem);
  }
  // A glTF whose external buffer is cut short.
  const std::string gdir = kModels + "glTF2/BoxTextured-glTF/";
  for (const char* f : {"BoxTextured.gltf", "CesiumLogoFlat.png"})
    testutil::write_text(dir.path(f), testutil::read_text(gdir + f));
  const std::string bin = testutil::read_text(gdir + "BoxTextured0.bin");
  testutil::write_text(dir.path("BoxTextured0.bin"), bin.substr(0, bin.size() / 2));
  testutil::expect_input_error([&] { read_mesh(dir.path("BoxTextured.gltf")); }, dir.path("BoxTextured.gltf"),
                               "BoxTextured0.bin, requestedBytes 840, but got 420");
}
