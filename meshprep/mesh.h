// The mesh model shared by every stage of panoprep: an indexed triangle mesh
// with optional per-vertex attributes, per-face materials and, always, a
// per-face source map back to the faces of the file it was read from.
//
// Positions are double precision: art drops arrive with georeferenced
// coordinates (1e5..1e6 m) where float loses centimetres. Stages that need
// float (Embree) rebase to a local origin first.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace meshprep {

/// A material as panoprep needs it: colour only (shading comes from probes).
struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};  ///< linear RGBA factor
  float metallic = 0.0f;       ///< glTF metallic factor (reference bakes' specular colour)
  float roughness = 1.0f;      ///< glTF roughness factor (1: no highlight)
  /// Base colour texture: a path (absolute, or relative to the current
  /// directory) or, when `texture_data` is set, an embedded encoded image.
  std::string texture_path;
  std::vector<std::uint8_t> texture_data;  ///< encoded PNG/JPEG bytes
  std::string texture_mime;                ///< e.g. "image/png" when embedded

  bool has_texture() const { return !texture_path.empty() || !texture_data.empty(); }
};

/// Axis-aligned box; empty when min > max.
struct Box3 {
  glm::dvec3 min{std::numeric_limits<double>::infinity()};
  glm::dvec3 max{-std::numeric_limits<double>::infinity()};

  bool empty() const { return min.x > max.x; }
  void extend(const glm::dvec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  glm::dvec3 center() const { return 0.5 * (min + max); }
  glm::dvec3 size() const { return empty() ? glm::dvec3(0.0) : max - min; }
  double diagonal() const { return glm::length(size()); }
};

/// No face of an input file is ever lost silently: `face_source[f]` is the
/// index, in file order, of the input face (polygon) that face f came from.
constexpr std::uint32_t kNoMaterial = 0xffffffffu;

struct Mesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::vec3> normals;  ///< empty, or one per vertex
  std::vector<glm::vec2> uv0;      ///< empty, or one per vertex
  std::vector<glm::vec4> colors;   ///< empty, or one per vertex (linear RGBA)

  std::vector<glm::uvec3> faces;
  std::vector<std::uint32_t> face_material;  ///< empty, or one per face (kNoMaterial = none)
  std::vector<std::uint32_t> face_source;    ///< one per face, always
  std::vector<Material> materials;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t face_count() const { return faces.size(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_uv0() const { return !uv0.empty(); }
  bool has_colors() const { return !colors.empty(); }
  bool has_face_materials() const { return !face_material.empty(); }

  Box3 bounds() const;

  /// Adds `other` with its vertices transformed by `xf` (normals by its
  /// inverse transpose; winding flipped when det(xf) < 0). Attributes missing
  /// on one side are filled with defaults; materials are appended and
  /// re-indexed; face sources are offset by `source_offset`.
  void append(const Mesh& other, const glm::dmat4& xf, std::uint32_t source_offset);

  /// Throws std::logic_error describing the first broken invariant (attribute
  /// sizes, index ranges, material indices, finite positions).
  void validate() const;
};

/// Maps every position of `mesh` by p -> scale p + offset (scale > 0, as a
/// scene authored in other units or placed elsewhere); normals, attributes,
/// faces and sources are unchanged. Throws std::invalid_argument when scale
/// is not positive and finite or a mapped position is not finite.
void scale_and_move(Mesh& mesh, double scale, const glm::dvec3& offset);

/// A position as every printer writes one: "(x, y, z)".
struct Xyz {
  glm::dvec3 p;
};
std::ostream& operator<<(std::ostream& os, const Xyz& x);
std::ostream& operator<<(std::ostream& os, const Box3& b);
std::ostream& operator<<(std::ostream& os, const Mesh& m);

}  // namespace meshprep
