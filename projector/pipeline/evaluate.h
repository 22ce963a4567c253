// Evaluation of a simplified mesh: its silhouette against the dense mesh
// (evaluate/silhouette.h) and its projection against the probes' colour
// images (evaluate/score.h), as `check` and `sweep` judge a pair.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "meshprep/mesh.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/scene/layout.h"

namespace projector {

struct EvaluateOptions {
  bool silhouette = true;  ///< needs a dense mesh
  SilhouetteOptions silhouette_options;
  bool score = true;  ///< needs probes with colour images
  ScoreOptions score_options = leave_one_out_scores();

  /// Scores with leave one out: each probe predicted by the others.
  static ScoreOptions leave_one_out_scores() {
    ScoreOptions o;
    o.leave_one_out = true;
    return o;
  }
};

struct Evaluation {
  std::optional<SilhouetteReport> silhouette;  ///< when asked for and a dense mesh was given
  std::optional<ScoreReport> score;            ///< when asked for
  double seconds = 0;
};

std::ostream& operator<<(std::ostream& os, const EvaluateOptions& o);
/// The means of what was evaluated.
std::ostream& operator<<(std::ostream& os, const Evaluation& e);

/// Scores `simple`. `dense` may be null (no silhouette). Throws
/// meshprep::InputError as score() does (no probe with a colour image, an
/// unreadable image) when scores are asked for.
Evaluation evaluate(const meshprep::Mesh& simple, const meshprep::Mesh* dense, const std::string& layout_path,
                    const Layout& layout, const EvaluateOptions& opt = {});

}  // namespace projector
