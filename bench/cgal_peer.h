// CGAL's Lindstrom-Turk edge collapse as a peer for the decimation
// benchmark, in its own translation unit (CGAL is slow to compile).
#pragma once

#include <cstddef>
#include <string>

#include "meshprep/mesh.h"

namespace bench {

struct PeerResult {
  meshprep::Mesh mesh;  ///< positions and faces only
  double seconds = 0;   ///< the collapse alone (not the conversion)
  std::string note;     ///< what the conversion had to do, or why it failed
};

/// Simplifies a welded triangle mesh towards `target_faces` with
/// Surface_mesh_simplification::edge_collapse, Lindstrom-Turk cost and
/// placement, stopping at 1.5 x target_faces edges.
PeerResult cgal_lindstrom_turk(const meshprep::Mesh& welded, std::size_t target_faces);

}  // namespace bench
