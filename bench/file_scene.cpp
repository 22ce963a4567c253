#include "bench/file_scene.h"

#include <cstdlib>
#include <stdexcept>

#include "meshprep/io/mesh_io.h"
#include "projector/scene/layout.h"

std::optional<FileSceneSpec> file_scene_spec() {
  const char* env = std::getenv("PANOPREP_BENCH_SCENE");
  if (!env) return std::nullopt;
  const std::string spec = env;
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("PANOPREP_BENCH_SCENE='" + spec + "': " + why + " (MESH:LAYOUT[:FACES])");
  };
  const std::size_t first = spec.find(':');
  if (first == std::string::npos || first + 1 == spec.size()) throw bad("no layout");
  const std::size_t second = spec.find(':', first + 1);
  FileSceneSpec s;
  s.mesh = spec.substr(0, first);
  s.layout = spec.substr(first + 1, second == std::string::npos ? std::string::npos : second - first - 1);
  if (second != std::string::npos) {
    const std::string faces = spec.substr(second + 1);
    char* end = nullptr;
    const unsigned long long n = std::strtoull(faces.c_str(), &end, 10);
    if (faces.empty() || *end != '\0' || n == 0) throw bad("FACES must be a positive whole number");
    s.faces = static_cast<std::size_t>(n);
  }
  return s;
}

samples::SampleScene read_file_scene(const FileSceneSpec& spec) {
  samples::SampleScene s;
  s.mesh = meshprep::read_mesh(spec.mesh);
  s.layout = projector::read_layout(spec.layout);
  return s;
}
