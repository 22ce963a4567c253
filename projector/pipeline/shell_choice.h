// Which retopology shells to keep (meshprep/retopo/shells.h), judged as
// seen: the same budget decimated without the shells and with all of them,
// both scored against the dense mesh by the silhouette metrics (as
// `panoprep silhouette --pieces` charges them: each erring pixel to the
// dense piece that made it). A shell stays when the pieces it replaces
// carry less error with it than without:
//   (coverage error + wrong surface) / the run without shells' mean of those
//   + contour chamfer / that run's mean chamfer,
// summed over the pieces. The judge sees from the layout's probes and
// points sampled in its viewing region (its own seed), not its views: those
// stay for scoring the result (a layout of views alone is judged from them).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "meshprep/mesh.h"
#include "meshprep/retopo/shells.h"
#include "projector/scene/layout.h"

namespace projector {

struct ShellChoiceOptions {
  int width = 1024;       ///< of the depth renders
  int walk_samples = 12;  ///< points of the viewing region, beside the probes
  std::uint64_t seed = 7;
};

struct ShellChoice {
  std::vector<char> keep;  ///< a flag a candidate (1: kept)
  std::size_t kept = 0;
  /// Each candidate's error (the sum above) without and with the shells.
  std::vector<double> error_without, error_with;
  double seconds = 0;
};

/// `without` and `with` are `dense` (the cleaned input the candidates were
/// found in) decimated at the same budget without the shells and with all
/// of `candidates`. Throws std::invalid_argument when the layout has no
/// probe, view or walk volume to see from.
ShellChoice choose_shells(const meshprep::Mesh& dense, const meshprep::Mesh& without, const meshprep::Mesh& with,
                          const meshprep::ShellCandidates& candidates, const Layout& layout,
                          const ShellChoiceOptions& opt = {});

std::ostream& operator<<(std::ostream& os, const ShellChoice& c);

}  // namespace projector
