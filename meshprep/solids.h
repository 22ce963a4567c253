// Which parts of a mesh bound a solid, seen from outside: the surfaces
// through which no ray reaches a face turned away from its origin without
// crossing the surface first.
//
// A solid is an edge-connected set of faces in which every edge is shared
// by exactly two faces that run it in opposite directions (closed and
// consistently oriented), enclosing a positive signed volume (its normals
// point out). From a point outside its bounds (where the winding number is
// 0) a ray that reaches a point of a back face leaves the solid there, so it
// entered it before: the face is hidden from that point by the solid's own
// front. (A surface that passes through itself can hold regions of negative
// winding, where that fails; such meshes are not told apart here.)
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "meshprep/mesh.h"

namespace meshprep {

struct Solids {
  static constexpr std::uint32_t kNotSolid = 0xffffffffu;
  /// Per face: the solid it belongs to, or kNotSolid (its edge-connected
  /// part is open, non-manifold, inconsistently oriented, has a degenerate
  /// face or encloses no positive volume).
  std::vector<std::uint32_t> face_solid;
  std::vector<Box3> bounds;  ///< per solid
  std::size_t faces_in_solids = 0;
  /// Whether `p` is outside solid s's bounds, where a back face of it is
  /// hidden from p.
  bool outside(std::uint32_t s, const glm::dvec3& p) const {
    const Box3& b = bounds[s];
    return p.x < b.min.x || p.y < b.min.y || p.z < b.min.z || p.x > b.max.x || p.y > b.max.y || p.z > b.max.z;
  }
};

std::ostream& operator<<(std::ostream& os, const Solids& s);

/// The solids of `mesh` (faces joined across shared edges; indices as they
/// are, so an unwelded seam is an open border).
Solids find_solids(const Mesh& mesh);

}  // namespace meshprep
