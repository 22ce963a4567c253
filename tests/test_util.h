// Helpers shared by the tests: scratch folders, meshes built in code, and
// checks that an input error names its file and problem.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>

#include "meshprep/algo/random.h"
#include "meshprep/error.h"
#include "meshprep/mesh.h"
#include "projector/scene/layout.h"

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

/// The tests' seeded random numbers: the library's xorshift64.
using Xorshift = meshprep::Xorshift64;

/// A layout of probes p0, p1, ... at `positions` (no images, views or volumes).
projector::Layout layout_of(std::initializer_list<glm::dvec3> positions);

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
