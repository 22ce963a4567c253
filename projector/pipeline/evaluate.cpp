#include "projector/pipeline/evaluate.h"

#include <ostream>

#include "meshprep/util/timer.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const EvaluateOptions& o) {
  os << "EvaluateOptions[";
  if (o.silhouette) os << o.silhouette_options;
  if (o.silhouette && o.score) os << ", ";
  if (o.score) os << o.score_options;
  if (!o.silhouette && !o.score) os << "nothing";
  return os << "]";
}

std::ostream& operator<<(std::ostream& os, const Evaluation& e) {
  os << "Evaluation[";
  if (e.silhouette) os << "silhouette " << e.silhouette->mean;
  if (e.silhouette && e.score) os << ", ";
  if (e.score) os << "score " << e.score->mean;
  if (!e.silhouette && !e.score) os << "nothing";
  return os << ", " << e.seconds << " s]";
}

Evaluation evaluate(const meshprep::Mesh& simple, const meshprep::Mesh* dense, const std::string& layout_path,
                    const Layout& layout, const EvaluateOptions& opt) {
  meshprep::Timer t;
  Evaluation e;
  if (opt.silhouette && dense) e.silhouette = silhouette(*dense, simple, layout, opt.silhouette_options);
  if (opt.score) e.score = score(simple, layout_path, layout, opt.score_options);
  e.seconds = t.seconds();
  return e;
}

}  // namespace projector
