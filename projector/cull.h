// Culling of what no viewer can see: faces hidden from every place a
// viewer can be are removed before decimation (backs of buildings,
// undersides, interiors cost nothing).
//
// Conservative in two passes: 360 ray images from the probes, the views and
// `walk_samples` seeded points of the viewing region mark the faces they hit;
// every face not marked is then tested directly, with rays from its
// `face_test_viewpoints` nearest viewpoints to its centroid and to points
// near its corners (small faces that image rays step over are found this
// way). A face stays when any ray reaches it, or when it is within `ring`
// faces (by shared vertices) of a face that stays.
#pragma once

#include <cstdint>
#include <iosfwd>

#include "meshprep/mesh.h"
#include "projector/layout.h"

namespace projector {

struct CullOptions {
  int walk_samples = 32;   ///< extra viewpoints in the viewing region
  int image_width = 1024;  ///< width of the 360 ray images of the first pass
  int face_test_viewpoints = 16;
  int ring = 1;  ///< faces kept around the visible ones
  std::uint64_t seed = 1;
};

struct CullReport {
  std::size_t input_faces = 0, removed_faces = 0, viewpoints = 0;
  std::size_t found_by_images = 0, found_by_face_rays = 0, kept_by_ring = 0;
  double seconds = 0;
};

std::ostream& operator<<(std::ostream& os, const CullOptions& o);
std::ostream& operator<<(std::ostream& os, const CullReport& r);

CullReport cull_invisible(meshprep::Mesh& mesh, const Layout& layout, const CullOptions& opt = {});

}  // namespace projector
