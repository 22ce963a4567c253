#include "projector/pipeline/shell_choice.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>
#include <unordered_map>

#include "meshprep/stats.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/silhouette.h"

namespace projector {

namespace {

/// Each dense piece's error as the choice weighs it (coverage and wrong
/// surface, chamfer), by piece number.
struct PieceErrors {
  std::unordered_map<std::uint32_t, glm::dvec2> by_piece;
  glm::dvec2 mean{0.0};
};

PieceErrors piece_errors(const SilhouetteReport& r) {
  PieceErrors e;
  e.mean = {r.mean.coverage_error + r.mean.wrong_surface, r.mean.contour_chamfer_deg};
  for (const PieceSilhouette& p : r.pieces)
    e.by_piece[p.piece] = {p.coverage_error + p.wrong_surface, p.contour_chamfer_deg};
  return e;
}

/// The sum over `pieces` of their errors, each part a share of `scale`.
double weighed(const PieceErrors& e, const std::vector<std::uint32_t>& pieces, const glm::dvec2& scale) {
  glm::dvec2 sum(0.0);
  for (const std::uint32_t p : pieces)
    if (const auto it = e.by_piece.find(p); it != e.by_piece.end()) sum += it->second;
  return sum.x / std::max(scale.x, 1e-12) + sum.y / std::max(scale.y, 1e-12);
}

}  // namespace

ShellChoice choose_shells(const meshprep::Mesh& dense, const meshprep::Mesh& without, const meshprep::Mesh& with,
                          const meshprep::ShellCandidates& candidates, const Layout& layout,
                          const ShellChoiceOptions& opt) {
  const meshprep::Timer t0;
  const bool sampled = !layout.probes.empty() || !layout.walk_volumes.empty();
  if (!sampled && layout.views.empty())
    throw std::invalid_argument("choose_shells: the layout has no probe, view or walk volume to see from");
  Layout judge = layout;
  if (sampled) judge.views.clear();  // else the views are the only places to see from
  SilhouetteOptions so;
  so.width = opt.width;
  so.walk_samples = opt.walk_samples;
  so.seed = opt.seed;
  so.by_piece = true;
  const std::vector<SilhouetteReport> seen = silhouettes(dense, {&without, &with}, judge, so);
  const PieceErrors a = piece_errors(seen[0]), b = piece_errors(seen[1]);
  // The dense pieces each shell replaces, numbered as the metrics number them.
  const std::vector<std::uint32_t> piece_of =
      meshprep::face_pieces(dense.faces, dense.vertex_count(), meshprep::exact_position_weld(dense.positions));
  ShellChoice c;
  for (const meshprep::Shell& sh : candidates.shells) {
    std::vector<std::uint32_t> pieces;
    for (const std::uint32_t f : sh.replaced) pieces.push_back(piece_of[f]);
    std::sort(pieces.begin(), pieces.end());
    pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
    c.error_without.push_back(weighed(a, pieces, a.mean));
    c.error_with.push_back(weighed(b, pieces, a.mean));
    const bool keep = c.error_with.back() < c.error_without.back();
    c.keep.push_back(keep);
    c.kept += keep;
  }
  c.seconds = t0.seconds();
  return c;
}

std::ostream& operator<<(std::ostream& os, const ShellChoice& c) {
  os << "ShellChoice[" << c.kept << " of " << c.keep.size() << " kept";
  for (std::size_t i = 0; i < c.keep.size(); ++i)
    os << (i ? "; " : ": ") << i << (c.keep[i] ? " kept " : " left ") << c.error_without[i] << " -> "
       << c.error_with[i];
  return os << "; " << c.seconds << " s]";
}

}  // namespace projector
