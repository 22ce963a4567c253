// Fallback authoring: what artists painted by hand. For a simplified mesh,
// writes per-face vertex colours: RGB = the dense mesh's colour there (the
// flat-colour fallback for faces no probe sees) and alpha = (best probe + 1)
// / 255 for faces some probe sees (the vertex-alpha probe fallback), alpha 1
// for the others. Faces get their own vertices so that colours stay flat.
#pragma once

#include "meshprep/mesh.h"
#include "projector/scene/layout.h"

namespace projector {

/// The search along the normal as a fraction of the dense mesh's extent.
constexpr double kFallbackSearchPerExtent = 1.0 / 150;

struct FallbackAuthoringOptions {
  int samples_per_face = 4;  ///< the centroid and points towards the corners
  /// Metres along the normal to look for the dense surface; negative (the
  /// default): kFallbackSearchPerExtent x the dense mesh's extent (its
  /// bounds' diagonal: 0.5 m for the sample plaza's 74.5 m).
  double search_distance = -1.0;
};

struct FallbackAuthoringResult {
  meshprep::Mesh mesh;                 ///< the simplified mesh with colours
  std::size_t unseen_faces = 0;        ///< faces no probe sees (alpha 1, flat colour)
  std::size_t colored_from_dense = 0;  ///< faces whose colour was found on the dense mesh
};

FallbackAuthoringResult author_fallbacks(const meshprep::Mesh& simple, const meshprep::Mesh& dense,
                                         const Layout& layout, const FallbackAuthoringOptions& opt = {});

}  // namespace projector
