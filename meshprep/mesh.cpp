#include "meshprep/mesh.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace meshprep {

Box3 Mesh::bounds() const {
  Box3 b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

void scale_and_move(Mesh& mesh, double scale, const glm::dvec3& offset) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw std::invalid_argument("scale must be positive and finite, got " + std::to_string(scale));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    glm::dvec3& p = mesh.positions[i];
    p = scale * p + offset;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::invalid_argument("vertex " + std::to_string(i) + " is not finite once scaled and moved");
  }
}

namespace {

/// Room for `n` more without giving up geometric growth: many small appends
/// stay linear in all.
template <class V>
void reserve_more(V& v, std::size_t n) {
  if (v.size() + n > v.capacity()) v.reserve(std::max(v.size() + n, 2 * v.capacity()));
}

}  // namespace

void Mesh::append(const Mesh& other, const glm::dmat4& xf, std::uint32_t source_offset) {
  const std::size_t v0 = positions.size();
  const std::size_t f0 = faces.size();
  const bool was_empty = v0 == 0 && f0 == 0;
  const glm::dmat3 nxf = glm::transpose(glm::inverse(glm::dmat3(xf)));
  const bool flip = glm::determinant(glm::dmat3(xf)) < 0.0;

  reserve_more(positions, other.positions.size());
  for (const auto& p : other.positions) positions.push_back(glm::dvec3(xf * glm::dvec4(p, 1.0)));

  // An attribute present on either side is kept, with defaults on the other.
  auto merge_attr = [&](auto& mine, const auto& theirs, auto fill, auto map) {
    if (theirs.empty() && mine.empty()) return;
    if (mine.empty() && !was_empty) mine.assign(v0, fill);
    reserve_more(mine, other.positions.size());
    if (theirs.empty()) {
      mine.resize(v0 + other.positions.size(), fill);
    } else {
      for (const auto& a : theirs) mine.push_back(map(a));
    }
  };
  merge_attr(normals, other.normals, glm::vec3(0.0f), [&](const glm::vec3& n) {
    glm::dvec3 t = nxf * glm::dvec3(n);
    double len = glm::length(t);
    return len > 0.0 ? glm::vec3(t / len) : glm::vec3(0.0f);
  });
  merge_attr(uv0, other.uv0, glm::vec2(0.0f), [](const glm::vec2& t) { return t; });
  merge_attr(colors, other.colors, glm::vec4(1.0f), [](const glm::vec4& c) { return c; });

  const std::uint32_t m0 = static_cast<std::uint32_t>(materials.size());
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());

  reserve_more(faces, other.faces.size());
  for (const auto& f : other.faces) {
    glm::uvec3 g = f + glm::uvec3(static_cast<std::uint32_t>(v0));
    if (flip) std::swap(g.y, g.z);
    faces.push_back(g);
  }
  if (!other.face_material.empty() || !face_material.empty()) {
    face_material.resize(f0, kNoMaterial);
    if (other.face_material.empty()) {
      face_material.resize(f0 + other.faces.size(), kNoMaterial);
    } else {
      for (auto m : other.face_material) face_material.push_back(m == kNoMaterial ? m : m + m0);
    }
  }
  reserve_more(face_source, other.faces.size());
  for (auto s : other.face_source) face_source.push_back(s + source_offset);
}

void Mesh::validate() const {
  auto fail = [](const std::string& what) { throw std::logic_error("mesh invariant broken: " + what); };
  const std::size_t nv = positions.size();
  if (!normals.empty() && normals.size() != nv) fail("normals size != vertex count");
  if (!uv0.empty() && uv0.size() != nv) fail("uv0 size != vertex count");
  if (!colors.empty() && colors.size() != nv) fail("colors size != vertex count");
  if (face_source.size() != faces.size()) fail("face_source size != face count");
  if (!face_material.empty() && face_material.size() != faces.size()) fail("face_material size != face count");
  for (std::size_t i = 0; i < nv; ++i) {
    const auto& p = positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      std::ostringstream os;
      os << "vertex " << i << " is not finite";
      fail(os.str());
    }
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (faces[f][k] >= nv) {
        std::ostringstream os;
        os << "face " << f << " index " << faces[f][k] << " >= vertex count " << nv;
        fail(os.str());
      }
    }
  }
  for (std::size_t f = 0; f < face_material.size(); ++f) {
    if (face_material[f] != kNoMaterial && face_material[f] >= materials.size()) {
      std::ostringstream os;
      os << "face " << f << " material " << face_material[f] << " >= material count " << materials.size();
      fail(os.str());
    }
  }
}

std::ostream& operator<<(std::ostream& os, const Xyz& x) {
  return os << "(" << x.p.x << ", " << x.p.y << ", " << x.p.z << ")";
}

std::ostream& operator<<(std::ostream& os, const Box3& b) {
  if (b.empty()) return os << "Box3[empty]";
  return os << "Box3[" << Xyz{b.min} << " .. " << Xyz{b.max} << "]";
}

std::ostream& operator<<(std::ostream& os, const Mesh& m) {
  os << "Mesh[" << m.vertex_count() << " vertices, " << m.face_count() << " faces, " << m.materials.size()
     << " materials";
  if (m.has_normals()) os << ", normals";
  if (m.has_uv0()) os << ", uv0";
  if (m.has_colors()) os << ", colors";
  return os << "]";
}

}  // namespace meshprep
