// Spatial order: a mesh's vertices renumbered along a Morton (Z-order)
// curve of their positions, and its faces ordered by their first vertex in
// that order. What is near in space is then near in memory, whatever order
// the file had: the decimator's walks, which work on blocks of consecutive
// vertices, stay inside their block and in cache.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "meshprep/mesh.h"

namespace meshprep {

/// An order of a mesh's vertices and faces: for each new vertex and face,
/// its old index (what sort_spatially() applied; apply_order() applies one).
struct SpatialOrder {
  std::vector<std::uint32_t> old_vertex, old_face;
};
std::ostream& operator<<(std::ostream& os, const SpatialOrder& o);

/// Renumbers the vertices of `m` by the Morton code of their position (16
/// bits an axis over the bounds: cells of 1 / 65536 of each side; ties keep
/// their order) and orders the faces by their lowest new vertex (ties keep
/// their order). Per-vertex and per-face arrays move with them; face_source
/// keeps each face's provenance, and corners keep their winding. The
/// surface is unchanged. Returns the permutations applied.
SpatialOrder sort_spatially(Mesh& m);

/// Puts `m` in the order `o` gives (each new vertex and face from its old
/// index; both must be permutations), with every per-vertex and per-face
/// array and the corners' indices following: the surface is unchanged.
void apply_order(Mesh& m, const SpatialOrder& o);

/// The fraction of the faces of `m` whose vertices lie in more than one
/// block of `block` consecutive vertex indices (0 for no faces).
double spanning_faces(const Mesh& m, std::uint32_t block);

}  // namespace meshprep
