// Splitting non-manifold vertices: where separate surfaces share a vertex
// (a pedestal's bottom welded to the ground at coincident grid points, two
// boxes touching at a corner) or three or more faces share an edge, each
// fan of faces around the vertex gets a vertex of its own.
//
// Welding by position joins pieces that only touch; the decimator's link
// condition then refuses every collapse at the shared vertices, and the
// surfaces around them stay at input density. After the split
// every edge has one or two faces and every vertex one fan, and what only
// touched is separate again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <iosfwd>

#include "meshprep/mesh.h"

namespace meshprep {

struct ManifoldSplit {
  std::size_t vertices_split = 0;  ///< non-manifold vertices (more than one fan)
  std::size_t vertices_added = 0;  ///< copies made: each split vertex's fans beyond its first
};

std::ostream& operator<<(std::ostream& os, const ManifoldSplit& s);

/// Gives each fan of faces around a vertex its own vertex. Two faces around
/// v are in one fan when they share an edge (v, w) that no third face has
/// (orientation is not looked at). The first fan (that of v's lowest face)
/// keeps v; the copies are appended, with v's attributes, in vertex order.
/// Faces keep their index, material and source. Deterministic; parallel.
ManifoldSplit split_non_manifold_vertices(Mesh& mesh);

/// The faces around each vertex v: faces[start[v] .. start[v + 1]), in
/// increasing order (a compressed-row adjacency the caller already has).
struct VertexFaces {
  const std::vector<std::uint32_t>& start;
  const std::uint32_t* faces;
};

/// The same, with the caller's adjacency of `mesh` (decimation builds one
/// anyway: no second copy of three entries a face). The adjacency is stale
/// afterwards when anything was split.
ManifoldSplit split_non_manifold_vertices(Mesh& mesh, const VertexFaces& around);

/// What split_non_manifold_vertices would do, without doing it.
ManifoldSplit count_non_manifold_vertices(const Mesh& mesh);

}  // namespace meshprep
