// A seeded mutation loop over every loader: each mutated file either loads
// as a valid mesh or is an InputError; nothing else (no other exception, and
// under the sanitizer build no memory error). Deterministic: a failure names
// the format, seed and iteration to replay.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "meshprep/io/mesh_io.h"
#include "tests/test_util.h"

using namespace meshprep;

namespace {

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(meshprep::seed_state(seed, 1)) {}
  std::size_t below(std::size_t n) { return n ? rng_.next() % n : 0; }

  std::string mutate(std::string s) {
    const int edits = 1 + static_cast<int>(below(4));
    for (int e = 0; e < edits; ++e) {
      if (s.empty()) s = "0";
      const std::size_t at = below(s.size());
      switch (below(8)) {
        case 0:
          s[at] ^= static_cast<char>(1 << below(8));
          break;
        case 1: {
          static const char vals[] = {0, '\xff', '\x7f', '\x80', '9', '-', ' ', '\n', '/', '.', 'e'};
          s[at] = vals[below(sizeof vals)];
          break;
        }
        case 2:
          s.resize(at);
          break;  // truncate
        case 3:
          s.erase(at, below(64));
          break;
        case 4:
          s.insert(at, s.substr(below(s.size()), below(64)));
          break;
        case 5: {
          static const char* toks[] = {"1e309",  "-1",         "4294967295", "nan",   "-0", "99999999999", "0",
                                       "1e-320", "2147483648", "inf",        "\"x\"", "[]", "{}",          "null"};
          s.insert(at, toks[below(sizeof toks / sizeof *toks)]);
          break;
        }
        case 6: {  // a little-endian 32-bit extreme
          static const std::uint32_t v[] = {0, 1, 0x7fffffffu, 0x80000000u, 0xffffffffu, 0x10000u};
          const std::uint32_t x = v[below(6)];
          if (at + 4 <= s.size()) std::memcpy(&s[at], &x, 4);
          break;
        }
        default: {  // swap two slices
          const std::size_t b = below(s.size()), n = below(16);
          if (at + n <= s.size() && b + n <= s.size())
            for (std::size_t i = 0; i < n; ++i) std::swap(s[at + i], s[b + i]);
        }
      }
    }
    return s;
  }

 private:
  meshprep::Xorshift64 rng_;
};

struct Seed {
  std::string name;
  MeshFormat format;
  std::string bytes;
};

std::vector<Seed> seeds(const testutil::ScratchDir& dir) {
  Mesh m = testutil::make_grid(2);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    m.uv0.emplace_back(0.5f, 0.5f);
    m.colors.emplace_back(0.2f, 0.4f, 0.6f, 1.0f);
    m.normals.emplace_back(0.0f, 1.0f, 0.0f);
  }
  m.materials.resize(1);
  m.materials[0].name = "m";
  m.face_material.assign(m.face_count(), 0);
  std::vector<Seed> out;
  for (const char* ext : {"glb", "gltf", "obj", "ply", "off", "stl"}) {
    const std::string p = dir.path(std::string("seed.") + ext);
    write_mesh(m, p);
    out.push_back({ext, *mesh_format_from_path(p), testutil::read_text(p)});
  }
  out.push_back({"ply-ascii", MeshFormat::Ply,
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"});
  out.push_back(
      {"stl-ascii", MeshFormat::Stl,
       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
       "endsolid t\n"});
  out.push_back({"obj-tuples", MeshFormat::Obj,
                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1\nf -1//1 -2//1 -3//1\n"});
  return out;
}

int iterations() {
  // PANOPREP_FUZZ_ITERATIONS lets a long run go deeper; the suite's default
  // keeps it to a few seconds.
  const char* env = std::getenv("PANOPREP_FUZZ_ITERATIONS");
  return env ? std::max(1, std::atoi(env)) : 2500;
}

}  // namespace

TEST(LoaderFuzz, MutatedFilesLoadOrFailCleanly) {
  testutil::ScratchDir dir;
  const int n = iterations();
  std::size_t loaded = 0, rejected = 0;
  for (const Seed& seed : seeds(dir)) {
    for (int i = 0; i < n; ++i) {
      Mutator mut(static_cast<std::uint64_t>(i) + 1000003ull * std::hash<std::string>()(seed.name));
      const std::string bytes = mut.mutate(seed.bytes);
      const std::string name = dir.path("fuzz." + seed.name);
      try {
        const Mesh mesh = read_mesh_from_memory(bytes, seed.format, name);
        EXPECT_NO_THROW(mesh.validate());
        ++loaded;
      } catch (const InputError& e) {
        ASSERT_EQ(e.file(), name);
        ++rejected;
      } catch (const std::exception& e) {
        FAIL() << seed.name << " iteration " << i << ": not an InputError: " << e.what();
      }
    }
  }
  // Both outcomes must occur, or the mutations are not exercising anything.
  EXPECT_GT(loaded, 0u);
  EXPECT_GT(rejected, 0u);
  std::printf("fuzz: %zu mutated files loaded, %zu rejected\n", loaded, rejected);
}
