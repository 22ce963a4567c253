// Helpers shared by the tests: scratch folders, meshes built in code, and
// checks that an input error names its file and problem.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "meshprep/error.h"
#include "meshprep/mesh.h"

namespace testutil {

/// A fresh folder under the build tree's temp area, removed afterwards.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

/// xorshift64: the tests' seeded random numbers, the same on every machine
/// and standard library.
class Xorshift {
 public:
  explicit Xorshift(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    s_ ^= s_ << 13, s_ ^= s_ >> 7, s_ ^= s_ << 17;
    return s_;
  }
  double uniform() { return double(next() >> 11) / 9007199254740992.0; }  ///< in [0, 1)
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>((next() >> 11) % n); }

 private:
  std::uint64_t s_;
};

/// A closed unit cube [0,1]^3, 8 shared vertices, 12 outward faces.
meshprep::Mesh make_cube(const glm::dvec3& lo = glm::dvec3(0.0), double size = 1.0);

/// A closed UV sphere of radius r about the origin: nu around, nv from pole
/// to pole, outward faces; face_source is each face's index.
meshprep::Mesh make_sphere(int nu, int nv, double r);

/// A quad grid in the XZ plane (y = 0), n x n quads over [0, size]^2.
meshprep::Mesh make_grid(int n, double size = 1.0);

/// Runs `fn` and expects an InputError whose message names `file` and
/// contains `problem` (case-sensitive).
void expect_input_error(const std::function<void()>& fn, const std::string& file, const std::string& problem);

/// Files in `dir` whose names contain ".tmp" (leftover temporaries).
int count_temporaries(const std::filesystem::path& dir);

}  // namespace testutil
