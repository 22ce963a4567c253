// The decimator's state and its parts (the contract is meshprep/decimate.h):
// the error model (error_model.cpp: quadrics of faces, open borders and
// contours; pieces), the passes of collapses (passes.cpp: ranking, the
// parallel and serial walks, placement, the validity checks, the collapse)
// and the result (output.cpp: compaction and provenance). Internal to
// meshprep; one Decimator decimates one mesh.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "meshprep/decimate.h"
#include "meshprep/decimate/manifold.h"
#include "meshprep/decimate/quadric.h"
#include "meshprep/decimate/viewing_region.h"
#include "meshprep/util/check.h"
#include "meshprep/util/timer.h"

namespace meshprep::decimation {

constexpr double kRadToDeg = 57.29577951308232;
constexpr std::uint32_t kRemovePiece = 0xffffffffu;
constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint32_t kRemoved = 0xfffffffeu;  ///< merged_into_ of a face removed with its piece
/// A pass stops taking collapses above this many times the cost at which it
/// would have met its goal (once a tenth of the goal is done), so that a
/// pass does not reach far past the error order a one-at-a-time decimator
/// would keep (meshoptimizer uses the same bound).
constexpr double kPassErrorBound = 1.5;
/// A survivor's edge, priced again after its collapse, is taken in the same
/// pass only at up to this many times the cost it was ranked at (and under
/// the pass's bound); dearer, it waits for the next pass's ranking
/// (docs/decimation.md, "How the defaults were chosen").
constexpr double kRepriceBound = 1.5;
/// A thin piece's contour planes weigh its weight (thin_piece_size /
/// thickness) to this power; its face planes weigh the whole weight. Its
/// outline is held where it is seen, which the face planes weigh only
/// through the area (docs/decimation.md, "How the defaults were chosen").
constexpr double kThinContourPower = 0.5;
/// Quadric errors up to this x their area (1e-6 rad RMS) are rounding:
/// they neither move a vertex off an exact position nor count as error.
constexpr double kRoundingCost = 1e-12;
/// The weight of a hidden face's planes (DecimateOptions::hidden_sources),
/// against 1 for a seen one: small enough to leave them out of what is
/// judged, large enough to keep their borders in place.
constexpr double kHiddenWeight = 1e-3;
constexpr std::size_t kMaxValence = 40;  ///< faces around a vertex after a collapse
constexpr std::uint32_t kBlock = 4096;   ///< vertices per parallel block (fixed: results do not depend on threads)
/// Vertices per block of a pass's parallel part: large, as a collapse
/// reaching across blocks waits for the shifted blocks or the serial part.
constexpr std::uint32_t kOwnBlock = 16384;
constexpr std::uint32_t kHalfBlock = kOwnBlock / 2;    ///< the shift of the second grid of blocks (shifted_part)
constexpr std::uint32_t kSerialWalk = (1u << 20) - 1;  ///< the serial part's walk id (block ids are below)
constexpr std::size_t kMinRound = 1024;                ///< fewer candidates than this: the serial part takes them

/// Whether face `t` has vertex `w`.
inline bool has_vertex(const glm::uvec3& t, std::uint32_t w) { return t.x == w || t.y == w || t.z == w; }

/// Where an edge's collapse puts the survivor, and what it costs.
struct Placement {
  double cost;         ///< for ordering (error plus a tie-break)
  double error;        ///< the quadric error alone
  std::uint32_t u, v;  ///< collapse u into v
  glm::dvec3 target;
};

/// An edge (a, b) or a piece in a pass's ranking: 16 bytes, as there are
/// millions; the placement is computed again for the few taken.
struct Candidate {
  std::uint32_t key;   ///< sort_key of the cost (error plus a tie-break)
  float error_deg;     ///< the RMS angle over the area it moves
  std::uint32_t a, b;  ///< the edge as evaluate() takes it; a == kRemovePiece: remove piece b
};

/// What one walk over a pass's candidates did: a block's in the parallel
/// part, or the serial part's.
struct Walk {
  std::uint32_t id = 0;  ///< the block (primary, then shifted), or kSerialWalk
  /// A shifted block's walk (shifted_part): each candidate's reach is
  /// checked when it comes up, as the vertices' inside_ flags are of the
  /// primary blocks.
  bool shifted = false;
  std::uint64_t counter = 0;  ///< valid()'s marks are (counter << 20 | id): unique over all walks and passes
  std::size_t collapses = 0, pieces = 0, removed_faces = 0, tried = 0, scanned = 0;
  std::size_t removed_counted = 0;  ///< of removed_faces, those the target counts (Decimator::counted_)
  double max_error = 0;
  bool over_limit = false, kept_last_piece = false;
  std::vector<std::uint32_t> deferred;  ///< candidates left to the next part
  std::vector<std::uint32_t> fu, fv;    ///< valid()'s live faces at u and at v (collapse() reads fu)
  /// The last collapse valid() accepted: the faces on its edge, and the
  /// faces that take over their areas (kNone: none is left around).
  std::uint32_t dying[2] = {kNone, kNone}, heir[2] = {kNone, kNone};
  int n_dying = 0;
  void add(const Walk& o) {
    collapses += o.collapses, pieces += o.pieces, tried += o.tried, scanned += o.scanned;
    max_error = std::max(max_error, o.max_error);
    over_limit |= o.over_limit, kept_last_piece |= o.kept_last_piece;
  }
};

/// What one pass did, for the result and the progress.
struct PassOutcome {
  std::size_t candidates = 0;  ///< ranked (0: nothing left to try)
  std::size_t collapses = 0, pieces = 0;
  std::size_t counted_removed = 0;  ///< faces the target counts that the pass removed
  double max_error = 0;
  bool over_limit = false, kept_last_piece = false;
};

/// Where a pass stops: the faces still to go and the last candidate under
/// its error bound (Decimator::key_goal_).
struct PassGoal {
  std::size_t alive_before = 0, counted_before = 0;
  std::size_t faces = 0;    ///< to remove: to the target, or all of them
  std::size_t key_end = 0;  ///< candidates [0, key_end) are at or under the bound
};

/// Wall seconds of a pass's parts (the trace).
struct PassTimes {
  Timer timer;
  double adjacency = 0, candidates = 0, sort = 0, parallel = 0, rest = 0;
  double lap() { return timer.lap(); }
};

/// Collapses in passes (after meshoptimizer's): each pass ranks every edge
/// by its quadric error, then takes collapses in that order. An edge at a
/// vertex a collapse of the pass absorbed waits for the next pass; one at a
/// survivor is priced again and taken when that is under the pass's bound
/// and near the cost it was ranked at (kRepriceBound). The pass
/// works on the vertex-to-face adjacency built at its start: faces keep
/// their index when a collapse moves them from u to v, so a survivor's faces
/// are in its list and those of the vertices it absorbed (chain_next_), and
/// dead faces are skipped. Checks read the faces' and positions' current
/// state. The adjacency is rebuilt between passes.
class Decimator {
 public:
  Decimator(Mesh& m, const DecimateOptions& opt);

  DecimateResult run();

  /// PANOPREP_DECIMATE_TRACE is set: a line a pass on stderr.
  bool tracing() const { return trace_; }
  /// What the constructor split (split_non_manifold_vertices).
  const ManifoldSplit& split() const { return split_; }
  /// Pieces weighted as thin (DecimateOptions::thin_piece_size).
  std::size_t thin_pieces() const { return thin_pieces_; }

 private:
  /// What a plane at a point weighs: its distances as angles (1 / D^2, D
  /// to the nearest place of the viewing region) and how much the views
  /// look there (1 + point_viewer_area x D^2 x the sum over the region's
  /// points of 1 / D_i^4: the points' viewers on top of the places'). A
  /// face's planes weigh area x both, its area in the error's mean the
  /// importance: errors stay angles, the points only raise their rank.
  /// Distances are never below min_view_distance.
  struct Weight {
    double inv_d2, importance;
  };
  Weight weight_at(const glm::dvec3& p) const;

  /// A quadric error `e` (area x squared tangents) over `area` as area x
  /// the angle squared (radians): the RMS tangent's angle, so that no
  /// collapse costs more than its area moving by 90 deg, as a removal.
  static double angle_cost(double e, double area) {
    if (!(area > 0) || !(e > 0)) return std::max(e, 0.0);
    const double a = std::atan(std::sqrt(e / area));
    return area * a * a;
  }

  /// Each vertex's quadric: its faces' planes weighted by area / D^2 (and
  /// by their piece's weight), and the planes of the open borders and
  /// contour edges at it. In parallel over vertices, each summing in a
  /// fixed order: nothing depends on threads.
  void build_quadrics();

  /// Connected pieces (by shared vertices): their vertices, faces, area and
  /// bounds, and the weight of thin ones (thin_piece_size). `face_area`: 0
  /// for a degenerate face. Returns each face's piece.
  std::vector<std::uint32_t> find_pieces(const std::vector<double>& face_area);

  /// Each piece's cost of removal: every face of it moving by the piece's
  /// radius (half its bounds' diagonal), priced as a collapse is: the
  /// angle_cost() of the faces' squared tangents (radius^2 / D^2) over their
  /// area, both weighted by the faces' importance (x the piece's weight).
  /// Pieces too small to be seen at the error reached vanish before larger
  /// ones are distorted (real scenes are thousands of pieces that no
  /// topology-keeping collapse takes below a few faces). `face_weight`:
  /// each face's weight_at() (0: degenerate).
  void price_pieces(const std::vector<std::uint32_t>& face_piece, const std::vector<double>& face_area,
                    const std::vector<Weight>& face_weight);

  /// The per-vertex marks and chains, sized for the passes.
  void start_passes();
  bool target_met() const;
  /// The stop's details once the passes end (StopReason).
  void finish_stop(DecimateResult& r, bool kept_last_piece) const;
  /// One pass: rank every candidate, take them in the parallel rounds, the
  /// shifted blocks and the serial walk, then drop the dead faces.
  PassOutcome run_pass(std::size_t index);
  /// The pass's goal from the sorted candidates (sets key_goal_).
  PassGoal pass_goal();
  void reset_pass_marks();
  /// The parallel rounds over candidates [0, goal.key_end); returns where
  /// they stopped. What the blocks left goes to `deferred`.
  std::size_t parallel_rounds(const PassGoal& goal, Walk& serial, std::vector<std::uint32_t>& deferred);
  /// In ranking order: what the blocks left, then candidates from `split`.
  void serial_walk(const PassGoal& goal, std::size_t split, const std::vector<std::uint32_t>& deferred, Walk& serial);
  void drop_dead_faces();
  void trace_pass(std::size_t index, const PassGoal& goal, const Walk& serial, std::size_t left_by_blocks,
                  std::size_t left_by_shifted, const PassTimes& t) const;

  /// Candidates [begin, end) by the blocks of vertices they lie in, each
  /// block walking its own in ranking order (in parallel: blocks touch
  /// disjoint vertices and faces, so results do not depend on threads).
  std::vector<Walk> parallel_part(std::size_t begin, std::size_t end);

  /// The candidates index(0 .. n) (indices into cands_, in ranking order),
  /// each walked in parallel by the block of `kOwnBlock` vertices its a lies
  /// in, the blocks' grid shifted down by `shift` vertices (0: the primary
  /// grid; walk ids from `first_id`). The last walk holds the piece
  /// removals, untaken; each walk's `deferred`, what it left.
  template <class Index>
  std::vector<Walk> walk_blocks(std::size_t n, Index index, std::uint32_t shift, std::uint32_t first_id);

  /// The first `count` of the candidates the blocks left (indices into
  /// cands_, in ranking order) are taken in parallel by the blocks of a
  /// grid shifted by half a block, when their reach lies inside one: they
  /// had crossed a primary block's boundary, which is a shifted block's
  /// middle. The rest stay in `deferred`, in ranking order, for the serial
  /// walk. Adds what the walks did to `total`.
  void shifted_part(std::vector<std::uint32_t>& deferred, std::size_t count, Walk& total);

  /// Whether every vertex of the live faces at a and at b (left in w.fu and
  /// w.fv) is in [lo, hi). It reads only faces that have a or b, which no
  /// other block's collapse can change.
  bool reach_inside(std::uint32_t a, std::uint32_t b, std::uint32_t lo, std::uint32_t hi, Walk& w) const;

  /// Takes candidate c (index ci) when it is valid. A block's walk
  /// (vertices [lo, hi)) leaves to the next part (the shifted blocks, then
  /// the serial walk) the collapses whose faces reach outside the block,
  /// and piece removals.
  void take(const Candidate& c, std::uint32_t ci, Walk& w, std::uint32_t lo, std::uint32_t hi);

  /// The walk is bound by memory latency: start loading the vertex data of
  /// a candidate a few places ahead.
  void prefetch(const Candidate& n) const;

  /// Returns the faces removed; adds those the target counted to `counted`.
  std::size_t remove_piece(std::uint32_t p, std::size_t& counted);

  /// Vertex-to-face adjacency of the live faces (CSR).
  void build_adjacency();

  /// Every edge's best collapse, and every live piece's removal.
  /// An edge whose ends kept their quadric and position since the last pass
  /// keeps its ranking from then (the lists are in (a, w) order, so a merge
  /// finds it); the others are evaluated again.
  void gather_candidates();

  static double key_cost(std::uint32_t key) {
    float f;
    std::memcpy(&f, &key, sizeof f);
    return f;
  }

  /// A quadric error (area x radians^2) as the RMS angle over `area`,
  /// degrees; 0 at or below rounding (kRoundingCost), so that a limit of 0
  /// takes every collapse that moves nothing, wherever the mesh stands.
  static double rms_deg(double cost, double area) {
    return area > 0 && cost > kRoundingCost * area ? std::sqrt(cost / area) * kRadToDeg : 0.0;
  }

  double error_deg(double cost, std::uint32_t u, std::uint32_t v) const {
    return rms_deg(cost, q_[u].area + q_[v].area);
  }

  Placement evaluate(std::uint32_t a, std::uint32_t b) const;

  /// Whether vectors a, b with a . b = `dot`, |a|^2 = `a2`, |b|^2 = `b2` make
  /// an angle above max_normal_turn_deg (dot < cos |a| |b|, squared).
  bool turned_too_far(double dot, double a2, double b2) const {
    const double c2 = cos_flip_ * cos_flip_ * a2 * b2;
    if (cos_flip_ >= 0) return dot < 0 || dot * dot < c2;
    return dot < 0 && dot * dot > c2;
  }

  /// The link condition (the collapse keeps the mesh a manifold, and makes
  /// no duplicate face), no vertex of more than kMaxValence faces, no face
  /// flipped, turned too far from its input face, or made degenerate.
  /// `have_faces`: walk.fu and walk.fv hold the live faces at u and at v already.
  bool valid(std::uint32_t u, std::uint32_t v, const glm::dvec3& p, Walk& walk, bool have_faces = false);

  /// Faces around u move to v (keeping their index); the one or two on the
  /// edge die, merging into the faces valid() found for them (`w` is the
  /// walk whose valid() accepted this collapse last).
  /// Returns the faces removed (1 or 2); adds those the target no longer
  /// counts (0 to 2) to `counted`.
  std::size_t collapse(std::uint32_t u, std::uint32_t v, const glm::dvec3& p, const Walk& w, std::size_t& counted);

  /// The live face across edge (u, x), else across (v, x), else any live
  /// face around u or v that the collapse keeps; kNone when there is none.
  std::uint32_t survivor(const Walk& w, std::uint32_t x, const std::uint32_t dying[2]) const;

  /// The live faces at x (this pass's lists of x and of the vertices it
  /// absorbed) into `out`.
  void faces_at(std::uint32_t x, std::vector<std::uint32_t>& out) const {
    out.clear();
    for (std::uint32_t y = x; y != kNone; y = chain_next_[y])
      for (std::uint32_t j = adj_start_[y]; j < adj_start_[y + 1]; ++j)
        if (face_alive_[adj_[j]]) {
          PANOPREP_DCHECK(has_vertex(m_.faces[adj_[j]], x));  // the chain holds x's faces only
          out.push_back(adj_[j]);
        }
  }

  /// Debug builds: every live face has three distinct live vertices.
  void check_faces() const;

  /// Face f (its index at the start: faces keep it through collapses) is
  /// one no viewer sees (DecimateOptions::hidden_sources).
  bool hidden(std::uint32_t f) const {
    return !opt_.hidden_sources.empty() &&
           std::binary_search(opt_.hidden_sources.begin(), opt_.hidden_sources.end(), m_.face_source[f]);
  }

  /// The part of x's quadric that seen faces made (with hidden faces: the
  /// planes of hidden faces, and of edges between hidden faces only, left
  /// out).
  const Quadric& seen_quadric(std::uint32_t x) const { return seen_slot_[x] == kNone ? q_[x] : seen_q_[seen_slot_[x]]; }

  /// A collapse's error as seen: the RMS angle over the seen faces the
  /// survivor stands for (their weighted area), degrees. Without hidden
  /// faces, the collapse's error. Collapses among hidden faces only move
  /// nothing a viewer sees: 0.
  double seen_error_deg(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) const {
    Quadric s = seen_quadric(u);
    s += seen_quadric(v);
    return rms_deg(angle_cost(s.eval(p - centre_), s.area), s.area);
  }

  /// Face f is hidden but in the margin next to seen faces
  /// (DecimateOptions::hidden_margin): it counts as seen for the target
  /// and the drop.
  bool in_margin(std::uint32_t f) const {
    return !opt_.hidden_margin.empty() &&
           std::binary_search(opt_.hidden_margin.begin(), opt_.hidden_margin.end(), m_.face_source[f]);
  }

  /// The face at the end of f's merges: live (merged_into_ kNone) or gone
  /// (kRemoved). Compresses the path on the way.
  std::uint32_t chain_end(std::uint32_t f);

  /// Drops the live faces that stand for hidden faces only; returns how many.
  std::size_t drop_hidden();

  void compact(DecimateResult& r);
  /// DecimateOptions::recheck_hidden on the live faces: those of hidden
  /// faces only that are seen now become counted. Returns how many.
  std::size_t recheck_hidden();

  /// Every input face's output face (following merges), as lists per output
  /// face of the input faces' sources.
  void provenance(DecimateResult& r);

  Mesh& m_;
  const DecimateOptions& opt_;
  const bool trace_ = std::getenv("PANOPREP_DECIMATE_TRACE") != nullptr;  ///< a line a pass on stderr
  ManifoldSplit split_;
  ViewingRegion viewing_;
  glm::dvec3 centre_{0.0};  ///< quadrics are of positions - centre_
  double cos_flip_ = 0, tie_scale_ = 0;
  double point_viewer_area_ = 0;  ///< DecimateOptions::point_viewer_area, resolved
  std::vector<Quadric> q_;
  std::vector<glm::vec3> stands_for_;       ///< per face: the area-weighted normal of the input faces merged into it
  std::vector<std::uint32_t> merged_into_;  ///< per input face: the face it merged into, kNone, or kRemoved
  /// Per face: it stands for a seen input face or one in the margin
  /// (every face without DecimateOptions::hidden_sources). A seen face
  /// merging into a hidden one makes it seen.
  std::vector<char> seen_;
  /// The live faces that are seen: what the target counts. Those that
  /// stand for hidden faces only are dropped at the end (drop_hidden), so
  /// the output reaches the target in seen faces alone.
  std::size_t counted_ = 0;
  bool all_hidden_ = false;  ///< every face is hidden: none is dropped (DecimateResult::all_hidden says so)
  /// Some faces are hidden (DecimateOptions::hidden_sources) and some not:
  /// errors are judged on the seen faces' part of the quadrics.
  bool has_hidden_ = false;
  /// Per vertex: its slot in seen_q_, or kNone when its quadric is all of
  /// seen faces. Only vertices that stand for some hidden face have one (a
  /// survivor takes over the slot of the vertex it absorbs).
  std::vector<std::uint32_t> seen_slot_;
  std::vector<Quadric> seen_q_;
  std::vector<char> face_alive_, vert_alive_;
  std::vector<char> touched_;  ///< per vertex: in a collapse (its ranking is stale) or a removal this pass
  /// Per vertex, at the pass's start: every vertex of its faces is in its
  /// block of the parallel part (kOwnBlock). Collapses inside a block keep
  /// it so, and no other collapse runs during the parallel part.
  std::vector<char> inside_;
  std::vector<std::uint32_t> live_;  ///< live faces, in index order
  std::size_t alive_ = 0;            ///< live faces during a pass
  std::vector<std::uint32_t> adj_start_, adj_, fill_;
  std::vector<Candidate> cands_, scratch_;
  std::vector<std::vector<Candidate>> per_block_, prev_block_;
  /// Within a pass: the vertices a survivor absorbed, as a chain from it
  /// (their lists hold its faces now).
  std::vector<std::uint32_t> chain_next_, chain_tail_;
  std::uint32_t key_goal_ = 0;             ///< the pass's bound (a sort key) on collapses, as ranked or re-priced
  std::vector<std::uint32_t> changed_at_;  ///< per vertex: the last pass that moved it (or changed its quadric)
  std::uint32_t pass_ = 0;
  std::size_t rejected_ = 0;           ///< collapses the last pass tried and found invalid
  std::vector<std::uint64_t> mark_;    ///< per vertex: the mark of the valid() call that saw it
  std::vector<std::uint64_t> epochs_;  ///< per walk id (blocks, shifted blocks, the serial part): its mark counter
  std::vector<std::uint32_t> piece_of_, piece_faces_, piece_start_, piece_vertices_;
  std::vector<std::uint32_t> piece_seen_;  ///< per piece: its live faces the target counts (seen_)
  std::vector<double> piece_cost_;
  std::vector<double> piece_error_deg_;  ///< the angle a piece's removal moves its faces by (price_pieces)
  std::vector<Box3> piece_box_;
  std::vector<double> piece_weight_;  ///< of its faces' planes and its removal: above 1 for thin pieces
  std::size_t thin_pieces_ = 0;
};

}  // namespace meshprep::decimation
