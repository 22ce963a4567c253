// What `panoprep info` reports about a mesh: counts, bounds, topology.
#pragma once

#include <cstdint>
#include <iosfwd>

#include "meshprep/mesh.h"

namespace meshprep {

struct TopologyCounts {
  std::size_t vertices = 0;            ///< distinct vertices (after the weld, if any)
  std::size_t components = 0;          ///< connected by shared vertices; isolated vertices not counted
  std::size_t border_edges = 0;        ///< edges with exactly one face
  std::size_t non_manifold_edges = 0;  ///< edges with three or more faces
  std::size_t unreferenced_vertices = 0;
};

struct MeshStats {
  std::size_t vertices = 0, faces = 0, materials = 0;
  Box3 bounds;
  std::size_t degenerate_faces = 0;  ///< a repeated vertex or zero area
  TopologyCounts as_indexed;         ///< topology of the indices as stored
  TopologyCounts welded;             ///< after welding exactly coincident positions
  /// Welded: the solids (meshprep/solids.h: closed, consistently oriented,
  /// normals out; culling knows their back faces hidden without rays) and
  /// the faces in them.
  std::size_t welded_solids = 0, welded_faces_in_solids = 0;
  bool has_normals = false, has_uv0 = false, has_colors = false;
  std::size_t textured_materials = 0;
};

/// Edge and component counts of `faces` over `vertex_count` vertices, where
/// `remap` (if not empty) maps each vertex to its representative.
TopologyCounts count_topology(const std::vector<glm::uvec3>& faces, std::size_t vertex_count,
                              const std::vector<std::uint32_t>& remap = {});

/// Each face's connected piece (faces joined by shared vertices, after
/// `remap` if not empty), numbered in the order of each piece's first face.
/// `pieces` (if set) receives how many there are.
std::vector<std::uint32_t> face_pieces(const std::vector<glm::uvec3>& faces, std::size_t vertex_count,
                                       const std::vector<std::uint32_t>& remap = {}, std::size_t* pieces = nullptr);

/// Maps each vertex to the first vertex with exactly the same position.
std::vector<std::uint32_t> exact_position_weld(const std::vector<glm::dvec3>& positions,
                                               std::size_t* distinct = nullptr);

MeshStats compute_stats(const Mesh& mesh);

std::ostream& operator<<(std::ostream& os, const TopologyCounts& t);
std::ostream& operator<<(std::ostream& os, const MeshStats& s);

}  // namespace meshprep
