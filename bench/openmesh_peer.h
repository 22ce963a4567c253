// OpenMesh's quadric decimater as a peer for the decimation benchmark.
#pragma once

#include <cstddef>

#include "bench/cgal_peer.h"
#include "meshprep/mesh.h"

namespace bench {

/// Simplifies a welded triangle mesh to `target_faces` with OpenMesh's
/// Decimater and its quadric module (ModQuadricT, no error bound), the
/// faces OpenMesh cannot fit into its half-edge structure left out (the
/// note counts them).
PeerResult openmesh_quadric(const meshprep::Mesh& welded, std::size_t target_faces);

}  // namespace bench
