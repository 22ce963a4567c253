// STL, binary and ASCII. STL has no shared vertices: each facet brings three
// (panoprep's clean step welds them). Facet normals are not kept.
#include <cmath>
#include <cstring>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"
#include "meshprep/io/text_scanner.h"

namespace meshprep::io {

namespace {

Mesh read_binary(std::string_view b, const std::string& path) {
  std::uint32_t n;
  std::memcpy(&n, b.data() + 80, 4);
  Mesh mesh;
  mesh.positions.resize(std::size_t(n) * 3);
  mesh.faces.resize(n);
  mesh.face_source.resize(n);
  for (std::uint32_t f = 0; f < n; ++f) {
    const char* rec = b.data() + 84 + std::size_t(f) * 50;
    for (int k = 0; k < 3; ++k) {
      float v[3];
      std::memcpy(v, rec + 12 + 12 * k, 12);
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        throw InputError(path, "facet " + std::to_string(f) + " has a non-finite vertex");
      mesh.positions[std::size_t(f) * 3 + k] = glm::dvec3(v[0], v[1], v[2]);
    }
    mesh.faces[f] = glm::uvec3(3 * f, 3 * f + 1, 3 * f + 2);
    mesh.face_source[f] = f;
  }
  return mesh;
}

Mesh read_ascii(std::string_view b, const std::string& path) {
  TextScanner s(b);
  Mesh mesh;
  int in_loop = -1;  // vertices seen in the current loop; -1 outside a loop
  bool solid = false;
  auto bad = [&](const std::string& what) {
    throw InputError(path, "line " + std::to_string(s.line_number()) + ": " + what);
  };
  while (s.next_line()) {
    std::string_view key = s.token();
    if (key.empty()) continue;
    if (key == "solid")
      solid = true;
    else if (key == "outer")
      in_loop = 0;
    else if (key == "vertex") {
      if (in_loop < 0) bad("vertex outside a facet loop");
      if (in_loop >= 3) bad("facet with more than 3 vertices");
      glm::dvec3 p;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(s.token(), p[k])) bad("bad vertex coordinate");
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) bad("vertex is not finite");
      mesh.positions.push_back(p);
      ++in_loop;
    } else if (key == "endloop") {
      if (in_loop != 3) bad("facet with " + std::to_string(std::max(in_loop, 0)) + " vertices (3 needed)");
      const auto v0 = static_cast<std::uint32_t>(mesh.positions.size() - 3);
      mesh.face_source.push_back(static_cast<std::uint32_t>(mesh.faces.size()));
      mesh.faces.emplace_back(v0, v0 + 1, v0 + 2);
      in_loop = -1;
    } else if (key != "facet" && key != "endfacet" && key != "endsolid") {
      bad("unexpected '" + std::string(key) + "'");
    }
  }
  if (!solid) throw InputError(path, "not an STL file");
  if (in_loop >= 0) throw InputError(path, "file is truncated (inside a facet)");
  return mesh;
}

}  // namespace

Mesh read_stl(std::string_view b, const std::string& path, Diagnostics&) {
  if (b.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, b.data() + 80, 4);
    if (84 + std::uint64_t(n) * 50 == b.size()) return read_binary(b, path);
  }
  // ASCII files start with "solid"; binary ones may too, so only text that
  // parses as ASCII STL counts.
  std::size_t i = 0;
  while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
  if (b.substr(i, 5) == "solid") {
    bool binaryish = false;
    for (std::size_t k = 0; k < std::min<std::size_t>(b.size(), 512) && !binaryish; ++k) binaryish = b[k] == '\0';
    if (!binaryish) return read_ascii(b, path);
  }
  if (b.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, b.data() + 80, 4);
    throw InputError(path, "binary STL claims " + std::to_string(n) + " facets (" +
                               std::to_string(84 + std::uint64_t(n) * 50) + " bytes) but the file has " +
                               std::to_string(b.size()) + " bytes");
  }
  throw InputError(path, "not an STL file (too short for binary, no 'solid' for ASCII)");
}

std::string write_stl(const Mesh& mesh) {
  std::string out(80, '\0');
  std::memcpy(out.data(), "panoprep binary STL", 19);
  if (mesh.face_count() > 0xffffffffu) throw std::length_error("too many faces for STL");
  const std::uint32_t n = static_cast<std::uint32_t>(mesh.face_count());
  out.append(reinterpret_cast<const char*>(&n), 4);
  out.reserve(84 + std::size_t(n) * 50);
  for (const auto& f : mesh.faces) {
    const glm::dvec3 a = mesh.positions[f.x], b = mesh.positions[f.y], c = mesh.positions[f.z];
    glm::dvec3 nrm = glm::cross(b - a, c - a);
    const double len = glm::length(nrm);
    nrm = len > 0 ? nrm / len : glm::dvec3(0.0);
    float rec[12];
    const glm::dvec3* vs[4] = {&nrm, &a, &b, &c};
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 3; ++j) rec[3 * k + j] = static_cast<float>((*vs[k])[j]);
    out.append(reinterpret_cast<const char*>(rec), 48);
    out.append(2, '\0');
  }
  return out;
}

}  // namespace meshprep::io
