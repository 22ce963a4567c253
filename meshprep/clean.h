// Cleaning an export for decimation: weld vertices that lie within a
// tolerance (relative to the bounding-box diagonal), then drop degenerate
// and duplicate faces and unreferenced vertices. Attributes go with the
// first vertex of each weld group (colour comes from the probes); face
// sources and materials are kept.
#pragma once

#include <cstddef>
#include <iosfwd>

#include "meshprep/mesh.h"

namespace meshprep {

struct CleanOptions {
  double weld_tolerance = 1e-6;  ///< x the bounding-box diagonal (0: exact positions only)
  bool remove_degenerate = true;
  bool remove_duplicates = true;  ///< the same three vertices in any order and winding
};

struct CleanReport {
  std::size_t input_vertices = 0, input_faces = 0;
  std::size_t welded_vertices = 0;        ///< vertices merged into another
  std::size_t degenerate_faces = 0;       ///< removed: a repeated vertex after the weld, or zero area
  std::size_t duplicate_faces = 0;        ///< removed
  std::size_t unreferenced_vertices = 0;  ///< removed
  std::size_t output_vertices = 0, output_faces = 0;
};

std::ostream& operator<<(std::ostream& os, const CleanOptions& o);
std::ostream& operator<<(std::ostream& os, const CleanReport& r);

/// Cleans `mesh` in place and says what it did.
CleanReport clean(Mesh& mesh, const CleanOptions& opt = {});

}  // namespace meshprep
