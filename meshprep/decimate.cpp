#include "meshprep/decimate.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "meshprep/manifold.h"
#include "meshprep/quadric.h"
#include "meshprep/util/check.h"
#include "meshprep/util/group_by.h"
#include "meshprep/util/radix_sort.h"

namespace meshprep {

namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr std::uint32_t kRemovePiece = 0xffffffffu;
constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint32_t kRemoved = 0xfffffffeu;  ///< merged_into_ of a face removed with its piece
/// A pass stops taking collapses above this many times the cost at which it
/// would have met its goal (once a tenth of the goal is done), so that a
/// pass does not reach far past the error order a one-at-a-time decimator
/// would keep (meshoptimizer uses the same bound).
constexpr double kPassErrorBound = 1.5;
constexpr std::size_t kMaxValence = 40;  ///< faces around a vertex after a collapse
constexpr std::uint32_t kBlock = 4096;   ///< vertices per parallel block (fixed: results do not depend on threads)
/// Vertices per block of a pass's parallel part: large, as a collapse
/// reaching across blocks waits for the serial part.
constexpr std::uint32_t kOwnBlock = 16384;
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
  std::uint32_t id = 0;       ///< the block, or kSerialWalk
  std::uint64_t counter = 0;  ///< valid()'s marks are (counter << 20 | id): unique over all walks and passes
  std::size_t collapses = 0, pieces = 0, removed_faces = 0, tried = 0, scanned = 0;
  double max_error = 0;
  bool over_limit = false, kept_last_piece = false;
  std::vector<std::uint32_t> deferred;  ///< candidates left to the serial part
  void add(const Walk& o) {
    collapses += o.collapses, pieces += o.pieces, tried += o.tried, scanned += o.scanned;
    max_error = std::max(max_error, o.max_error);
    over_limit |= o.over_limit, kept_last_piece |= o.kept_last_piece;
  }
};

/// Collapses in passes (as meshoptimizer does): each pass ranks every edge
/// by its quadric error, then takes collapses in that order as long as
/// neither end took part in a collapse of the pass already. The pass works
/// on the vertex-to-face adjacency built at its start: faces keep their
/// index when a collapse moves them from u to v, so the lists stay complete
/// for every vertex but the (locked) survivors, and dead faces are skipped.
/// Checks read the faces' and positions' current state. The adjacency is
/// rebuilt between passes.
class Decimator {
 public:
  Decimator(Mesh& m, const DecimateOptions& opt) : m_(m), opt_(opt) {
    const std::size_t nv = m.vertex_count(), nf = m.face_count();
    face_alive_.assign(nf, 1);
    vert_alive_.assign(nv, 1);
    live_.resize(nf);
    for (std::uint32_t f = 0; f < nf; ++f) live_[f] = f;
    const Box3 bounds = m.bounds();
    viewing_ = opt.viewing.empty() ? ViewingRegion::around(bounds) : opt.viewing;
    // Quadrics are of positions about the centre of the bounds: of absolute
    // positions far from the origin (|p|^2 ~ 1e11 at 500 km) they lose the
    // digits that rank small collapses. Positions themselves stay as they
    // are (what does not move keeps its exact input value).
    centre_ = bounds.center();
    cos_flip_ = std::cos(opt.max_normal_turn_deg / kRadToDeg);
    const double diag = std::max(bounds.diagonal(), 1e-9);
    tie_scale_ = 1e-14 / (diag * diag);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<double> face_area = build_quadrics();
    const auto t1 = std::chrono::steady_clock::now();
    if (opt_.remove_pieces) find_pieces(face_area);
    if (trace_)
      std::fprintf(stderr, "quadrics %.1f ms, pieces %.1f ms\n",
                   std::chrono::duration<double, std::milli>(t1 - t0).count(),
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    // A face is judged against the surface it stands for (stands_for_: the
    // area-weighted normal of the input faces merged into it), so turns
    // cannot add up to a fold over many collapses.
    merged_into_.assign(nf, kNone);
  }

  DecimateResult run() {
    DecimateResult r;
    r.input_faces = live_.size();
    r.stop_reason = "no valid collapse left";
    bool kept_last_piece = false;
    locked_.assign(m_.vertex_count(), 0);
    mark_.assign(m_.vertex_count(), 0);
    PANOPREP_CHECK(m_.vertex_count() / kOwnBlock + 1 < kSerialWalk);
    epochs_.assign(m_.vertex_count() / kOwnBlock + 2, 1);  // blocks, then the serial part
    changed_at_.assign(m_.vertex_count(), kNone);
    while (true) {
      if (opt_.target_faces > 0 && live_.size() <= opt_.target_faces) break;
      const auto t0 = std::chrono::steady_clock::now();
      build_adjacency();
      const auto t1 = std::chrono::steady_clock::now();
      pass_ = static_cast<std::uint32_t>(r.passes);
      gather_candidates();
      const auto t2 = std::chrono::steady_clock::now();
      if (cands_.empty()) break;
      radix_sort(cands_, scratch_, [](const Candidate& c) { return c.key; });

      const std::size_t alive_before = live_.size();
      const std::size_t goal = opt_.target_faces > 0 ? alive_before - opt_.target_faces : alive_before;
      const std::size_t edge_goal = goal / 2;  // an interior collapse removes two faces
      // The goal's rank counts past the collapses the last pass found
      // invalid: near the end they are the cheapest, and ranked first again.
      const std::size_t rank = edge_goal + rejected_;
      const std::uint32_t key_goal = opt_.target_faces > 0 && rank < cands_.size()
                                         ? sort_key(kPassErrorBound * key_cost(cands_[rank].key))
                                         : 0xffffffffu;
      std::fill(locked_.begin(), locked_.end(), 0);

      // The parallel part, in rounds over the ranking: each candidate of a
      // round is taken by the block of vertices it lies in, in ranking
      // order, when it reads and writes only that block's vertices and
      // faces; the others (and piece removals) wait for the serial part,
      // which then goes on in ranking order. A round has at most half as
      // many candidates as faces are still to go: it cannot pass the target.
      const std::size_t key_end = std::upper_bound(cands_.begin(), cands_.end(), key_goal,
                                                   [](std::uint32_t k, const Candidate& c) { return k < c.key; }) -
                                  cands_.begin();
      const auto t_sorted = std::chrono::steady_clock::now();
      Walk serial;
      std::vector<std::uint32_t> deferred;
      std::size_t split = 0;
      while (split < key_end) {
        const std::size_t room = opt_.target_faces > 0 ? (alive_ - opt_.target_faces) / 2 : key_end;
        if (room < kMinRound) break;
        const std::size_t end = std::min(key_end, split + room);
        for (Walk& w : parallel_part(split, end)) {
          alive_ -= w.removed_faces;
          deferred.insert(deferred.end(), w.deferred.begin(), w.deferred.end());
          serial.add(w);
        }
        split = end;
      }
      const auto t_parallel = std::chrono::steady_clock::now();
      serial.id = kSerialWalk;
      serial.counter = epochs_.back();
      std::sort(deferred.begin(), deferred.end());
      auto take_serial = [&](std::size_t ci) {
        const Candidate& c = cands_[ci];
        if (opt_.target_faces > 0 && alive_ <= opt_.target_faces) return false;
        if (c.key > key_goal && alive_before - alive_ > goal / 10) return false;
        take(c, std::uint32_t(ci), serial, 0, 0xffffffffu);
        alive_ -= serial.removed_faces;
        serial.removed_faces = 0;
        return true;
      };
      bool going = true;
      for (std::size_t i = 0; i < deferred.size() && going; ++i) {
        if (i + 8 < deferred.size()) prefetch(cands_[deferred[i + 8]]);
        going = take_serial(deferred[i]);
      }
      for (std::size_t ci = split; ci < cands_.size() && going; ++ci) {
        if (ci + 8 < cands_.size()) prefetch(cands_[ci + 8]);
        going = take_serial(ci);
      }
      epochs_.back() = serial.counter;
      r.max_error_deg = std::max(r.max_error_deg, serial.max_error);
      r.collapses += serial.collapses;
      r.pieces_removed += serial.pieces;
      kept_last_piece |= serial.kept_last_piece;
      const bool over_limit = serial.over_limit;
      const std::size_t done = serial.collapses + serial.pieces;
      rejected_ = serial.tried - serial.collapses;
      live_.erase(std::remove_if(live_.begin(), live_.end(), [&](std::uint32_t f) { return !face_alive_[f]; }),
                  live_.end());
      PANOPREP_DCHECK(live_.size() == alive_);
      check_faces();
      if (trace_) {
        const auto t3 = std::chrono::steady_clock::now();
        auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
        std::fprintf(
            stderr,
            "pass %zu: %zu -> %zu faces, %zu candidates, %zu scanned, %zu tried, %zu done, %zu waited for the "
            "serial part; adjacency %.1f ms, candidates %.1f ms, sort %.1f ms, parallel %.1f ms, rest %.1f ms\n",
            r.passes, alive_before, alive_, cands_.size(), serial.scanned, serial.tried, done, deferred.size(),
            ms(t0, t1), ms(t1, t2), ms(t2, t_sorted), ms(t_sorted, t_parallel), ms(t_parallel, t3));
      }
      if (done == 0) {
        if (over_limit) r.stop_reason = "error limit reached";
        break;
      }
      ++r.passes;
    }
    if (opt_.target_faces > 0 && live_.size() <= opt_.target_faces)
      r.stop_reason = "target faces reached";
    else if (kept_last_piece && r.stop_reason == "no valid collapse left")
      r.stop_reason = "no valid collapse left, and removing the last piece would leave nothing";
    compact(r);
    r.output_faces = m_.face_count();
    return r;
  }

 private:
  /// 1 / D^2, D the distance to the nearest place of the viewing region
  /// (never below min_view_distance). (The mean of 1 / D^2 over sampled
  /// viewpoints was tried: lower chamfer at 0.2 %, more wrong surface.)
  double inv_d2(const glm::dvec3& p) const {
    const double d2 = viewing_.distance2(p);
    return 1.0 / std::max(d2, opt_.min_view_distance * opt_.min_view_distance);
  }

  /// Each vertex's quadric: its faces' planes weighted by area / D^2, and
  /// the planes of the open borders and contour edges at it. In parallel
  /// over vertices, each summing in a fixed order: nothing depends on threads.
  /// Returns each face's area (0: degenerate).
  std::vector<double> build_quadrics() {
    const ContourEyes eyes(viewing_, opt_.contour_eye_spacing);
    const std::uint32_t nv = static_cast<std::uint32_t>(m_.vertex_count());
    const std::uint32_t nf = static_cast<std::uint32_t>(m_.face_count());
    alive_ = nf;
    build_adjacency();
    struct Plane {
      glm::dvec3 n;
      double d, w;
    };
    std::vector<Plane> plane(nf);
    std::vector<double> area(nf);  ///< 0: a degenerate face, left out
    // Which eyes each face is turned to, a bit each: an edge is a contour
    // from the eyes where its two faces' bits differ (one plane test per
    // face and eye, not per edge end and eye).
    const std::size_t words = eyes.words();
    std::vector<std::uint64_t> facing(opt_.contour_weight > 0 ? nf * words : 0, 0);
    stands_for_.resize(nf);
    tbb::parallel_for(std::uint32_t(0), (nf + kBlock - 1) / kBlock, [&](std::uint32_t blk) {
      for (std::uint32_t f = blk * kBlock; f < std::min(nf, (blk + 1) * kBlock); ++f) {
        const glm::uvec3 t = m_.faces[f];
        const glm::dvec3 a = m_.positions[t.x], b = m_.positions[t.y], c = m_.positions[t.z];
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double len = glm::length(n);
        stands_for_[f] = glm::vec3(0.5 * n);
        if (!(len > 0)) {
          plane[f] = {glm::dvec3(0.0), 0, 0};
          area[f] = 0;
          continue;
        }
        const glm::dvec3 u = n / len;
        plane[f] = {u, -glm::dot(u, a - centre_), 0.5 * len * inv_d2((a + b + c) / 3.0)};
        area[f] = 0.5 * len;
        if (!facing.empty()) eyes.facing(n, a, &facing[f * words]);
      }
    });
    q_.assign(nv, Quadric{});
    const std::uint32_t blocks = (nv + kBlock - 1) / kBlock;
    std::vector<std::size_t> edge_planes(blocks, 0);
    tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t blk) {
      std::vector<std::pair<std::uint32_t, std::uint32_t>> ring;  // (neighbour, face)
      std::size_t& count = edge_planes[blk];
      for (std::uint32_t x = blk * kBlock; x < std::min(nv, (blk + 1) * kBlock); ++x) {
        Quadric qx;
        ring.clear();
        for (std::uint32_t j = adj_start_[x]; j < adj_start_[x + 1]; ++j) {
          const std::uint32_t f = adj_[j];
          const Plane& pl = plane[f];
          if (!(area[f] > 0)) continue;
          Quadric q = Quadric::plane(pl.n, pl.d, pl.w);
          q.area = area[f];
          qx += q;
          for (int k = 0; k < 3; ++k)
            if (m_.faces[f][k] != x) ring.emplace_back(m_.faces[f][k], f);
        }
        // Each edge's planes are made at both of its ends, from the same
        // numbers (lower end first, faces in index order), and added to this
        // end only: no shared writes, nothing to store and add later.
        std::sort(ring.begin(), ring.end());
        for (std::size_t i = 0; i < ring.size();) {
          std::size_t j = i;
          while (j < ring.size() && ring[j].first == ring[i].first) ++j;
          const std::uint32_t y = ring[i].first;
          const glm::dvec3 a = m_.positions[std::min(x, y)], b = m_.positions[std::max(x, y)];
          const double el = glm::length(b - a);
          if (j - i == 1 && el > 0) {
            // An open border: the plane through it, perpendicular to its face.
            glm::dvec3 n = glm::cross(b - a, plane[ring[i].second].n);
            const double len = glm::length(n);
            if (len > 0) {
              n /= len;
              const double w = opt_.border_weight * el * el * inv_d2(0.5 * (a + b));
              qx += Quadric::plane(n, -glm::dot(n, a - centre_), w);
              ++count;
            }
          } else if (j - i == 2 && el > 0 && opt_.contour_weight > 0) {
            // A contour from a viewpoint: one face turned to it, the other
            // away. The plane through the edge and the eye holds the
            // contour's image in place; leaving it moves the contour by
            // (distance / D) radians.
            const std::uint32_t f1 = ring[i].second, f2 = ring[i + 1].second;
            if (glm::dot(plane[f1].n, plane[f2].n) > 1 - 1e-12) {
              i = j;  // coplanar faces: a contour from no eye off their plane
              continue;
            }
            for (std::size_t wd = 0; wd < words; ++wd)
              for (std::uint64_t bits = facing[f1 * words + wd] ^ facing[f2 * words + wd]; bits; bits &= bits - 1) {
                const std::size_t ei = wd * 64 + std::size_t(__builtin_ctzll(bits));
                const glm::dvec3 e = eyes.eye(ei);
                glm::dvec3 n = glm::cross(b - a, e - a);
                const double len = glm::length(n);
                if (!(len > 0)) continue;
                n /= len;
                const double D = std::max(glm::length(0.5 * (a + b) - e), opt_.min_view_distance);
                const double w = eyes.weight[ei] * opt_.contour_weight * el * el / (D * D);
                qx += Quadric::plane(n, -glm::dot(n, a - centre_), w);
                ++count;
              }
          }
          i = j;
        }
        q_[x] = qx;
      }
    });
    std::size_t n_edge_planes = 0;
    for (const std::size_t c : edge_planes) n_edge_planes += c;
    if (trace_) std::fprintf(stderr, "%zu edge planes, %zu viewpoints for contours\n", n_edge_planes / 2, eyes.size());
    return area;
  }

  /// Connected pieces (by shared vertices), each a candidate for removal at
  /// the cost of its whole area moving by the angle it subtends from the
  /// nearest viewing place: pieces too small to be seen at the error reached
  /// vanish before larger ones are distorted (real scenes are thousands of
  /// pieces that no topology-keeping collapse takes below a few faces).
  void find_pieces(const std::vector<double>& face_area) {
    const std::size_t nv = m_.vertex_count();
    std::vector<std::uint32_t> parent(nv);
    for (std::uint32_t i = 0; i < nv; ++i) parent[i] = i;
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    std::vector<char> used(nv, 0);
    for (const auto& f : m_.faces) {
      const std::uint32_t a = find(f.x), b = find(f.y);
      parent[b] = a;
      parent[find(f.z)] = find(a);
      used[f.x] = used[f.y] = used[f.z] = 1;
    }
    piece_of_.assign(nv, kNone);
    std::vector<std::uint32_t> id(nv, kNone);
    std::uint32_t n = 0;
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (!used[v]) continue;
      const std::uint32_t r = find(v);
      if (id[r] == kNone) id[r] = n++;
      piece_of_[v] = id[r];
    }
    // Vertices of each piece, grouped.
    Groups by_piece = group_by(nv, n, [&](std::size_t v) { return piece_of_[v]; });
    piece_start_ = std::move(by_piece.start);
    piece_vertices_ = std::move(by_piece.items);
    piece_faces_.assign(n, 0);
    piece_area_.assign(n, 0.0);
    std::vector<Box3> box(n);
    for (std::size_t f = 0; f < m_.face_count(); ++f) {
      const glm::uvec3 t = m_.faces[f];
      const std::uint32_t p = piece_of_[t.x];
      ++piece_faces_[p];
      piece_area_[p] += face_area[f];
      for (int k = 0; k < 3; ++k) box[p].extend(m_.positions[t[k]]);
    }
    piece_cost_.resize(n);
    for (std::uint32_t p = 0; p < n; ++p) {
      const double radius = 0.5 * box[p].diagonal();
      const double D = std::max(viewing_.distance(box[p].center()) - radius, opt_.min_view_distance);
      const double angle = std::atan(radius / D);
      piece_cost_[p] = piece_area_[p] * angle * angle;
    }
  }

  /// Candidates [begin, end) by the blocks of vertices they lie in, each
  /// block walking its own in ranking order (in parallel: blocks touch
  /// disjoint vertices and faces, so results do not depend on threads).
  std::vector<Walk> parallel_part(std::size_t begin, std::size_t end) {
    const std::uint32_t nv = static_cast<std::uint32_t>(m_.vertex_count());
    const std::uint32_t blocks = (nv + kOwnBlock - 1) / kOwnBlock;
    Groups by_block = group_by(end - begin, blocks + 1, [&](std::size_t i) {
      const Candidate& c = cands_[begin + i];
      return c.a == kRemovePiece ? blocks : c.a / kOwnBlock;
    });
    for (std::uint32_t& i : by_block.items) i += static_cast<std::uint32_t>(begin);
    std::vector<Walk> walks(blocks + 1);
    tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t b) {
      Walk& w = walks[b];
      w.id = b, w.counter = epochs_[b];
      const std::uint32_t lo = b * kOwnBlock, hi = std::min(nv, lo + kOwnBlock);
      const std::uint32_t* items = by_block.items.data() + by_block.start[b];
      const std::size_t n = by_block.start[b + 1] - by_block.start[b];
      for (std::size_t i = 0; i < n; ++i) {
        if (i + 8 < n) prefetch(cands_[items[i + 8]]);
        take(cands_[items[i]], items[i], w, lo, hi);
      }
      epochs_[b] = w.counter;
    });
    walks[blocks].deferred.assign(by_block.items.begin() + by_block.start[blocks], by_block.items.end());
    return walks;
  }

  /// Takes candidate c (index ci) when it is valid. A block's walk
  /// (vertices [lo, hi)) leaves to the serial part the collapses whose faces
  /// reach outside the block, and piece removals.
  void take(const Candidate& c, std::uint32_t ci, Walk& w, std::uint32_t lo, std::uint32_t hi) {
    const bool block = w.id != kSerialWalk;
    ++w.scanned;
    if (c.a == kRemovePiece) {
      if (block) return w.deferred.push_back(ci);
      const std::uint32_t piece = c.b;
      if (piece_faces_[piece] == 0) return;
      // Never the last piece: an empty mesh is no answer to any budget,
      // so the result stays above the target instead, and says why.
      if (piece_faces_[piece] >= alive_) {
        w.kept_last_piece = true;
        return;
      }
      if (opt_.max_error_deg > 0 && c.error_deg > opt_.max_error_deg) {
        w.over_limit = true;
        return;
      }
      if (piece_locked(piece)) return;  // a collapse in it this pass: next pass
      w.removed_faces += remove_piece(piece);
      w.max_error = std::max(w.max_error, double(c.error_deg));
      ++w.pieces;
      return;
    }
    if (c.a < lo || c.b >= hi) return w.deferred.push_back(ci);  // a < b
    if (locked_[c.a] || locked_[c.b]) return;
    if (opt_.max_error_deg > 0 && c.error_deg > opt_.max_error_deg) {
      w.over_limit = true;
      return;
    }
    if (block && !ring_inside(c.a, c.b, lo, hi)) return w.deferred.push_back(ci);
    const Placement pl = evaluate(c.a, c.b);  // as in the ranking: the same arithmetic, the same answer
    ++w.tried;
    if (!valid(pl.u, pl.v, pl.target, w)) return;
    locked_[c.a] = locked_[c.b] = 1;
    w.removed_faces += collapse(pl.u, pl.v, pl.target);
    w.max_error = std::max(w.max_error, double(c.error_deg));
    ++w.collapses;
  }

  /// Whether every live face at a or b has all its vertices in [lo, hi).
  bool ring_inside(std::uint32_t a, std::uint32_t b, std::uint32_t lo, std::uint32_t hi) const {
    for (const std::uint32_t x : {a, b})
      for (std::uint32_t j = adj_start_[x]; j < adj_start_[x + 1]; ++j) {
        if (!face_alive_[adj_[j]]) continue;
        const glm::uvec3 t = m_.faces[adj_[j]];
        for (int k = 0; k < 3; ++k)
          if (t[k] < lo || t[k] >= hi) return false;
      }
    return true;
  }

  /// The walk is bound by memory latency: start loading the vertex data of
  /// a candidate a few places ahead.
  void prefetch(const Candidate& n) const {
    if (n.a == kRemovePiece) return;
    __builtin_prefetch(&locked_[n.a]), __builtin_prefetch(&locked_[n.b]);
    __builtin_prefetch(&adj_start_[n.a]), __builtin_prefetch(&adj_start_[n.b]);
    __builtin_prefetch(&q_[n.a]), __builtin_prefetch(&q_[n.b]);
    __builtin_prefetch(&m_.positions[n.a]), __builtin_prefetch(&m_.positions[n.b]);
  }

  bool piece_locked(std::uint32_t p) const {
    for (std::uint32_t i = piece_start_[p]; i < piece_start_[p + 1]; ++i)
      if (locked_[piece_vertices_[i]]) return true;
    return false;
  }

  /// Returns the faces removed.
  std::size_t remove_piece(std::uint32_t p) {
    std::size_t removed = 0;
    // The adjacency is this pass's: it lists every live face of the piece at
    // some vertex of it, dead or alive (no collapse in the piece this pass).
    for (std::uint32_t i = piece_start_[p]; i < piece_start_[p + 1]; ++i) {
      const std::uint32_t v = piece_vertices_[i];
      for (std::uint32_t j = adj_start_[v]; j < adj_start_[v + 1]; ++j)
        if (face_alive_[adj_[j]]) {
          face_alive_[adj_[j]] = 0;
          merged_into_[adj_[j]] = kRemoved;
          ++removed;
        }
      vert_alive_[v] = 0;
      locked_[v] = 1;
    }
    piece_faces_[p] = 0;
    return removed;
  }

  /// Vertex-to-face adjacency of the live faces (CSR).
  void build_adjacency() {
    const std::size_t nv = m_.vertex_count();
    adj_start_.assign(nv + 1, 0);
    for (const std::uint32_t f : live_)
      for (int k = 0; k < 3; ++k) ++adj_start_[m_.faces[f][k] + 1];
    for (std::size_t v = 0; v < nv; ++v) adj_start_[v + 1] += adj_start_[v];
    adj_.resize(adj_start_[nv]);
    fill_.assign(adj_start_.begin(), adj_start_.end() - 1);
    for (const std::uint32_t f : live_)
      for (int k = 0; k < 3; ++k) adj_[fill_[m_.faces[f][k]]++] = f;
  }

  /// Every edge's best collapse, and every live piece's removal.
  /// An edge whose ends kept their quadric and position since the last pass
  /// keeps its ranking from then (the lists are in (a, w) order, so a merge
  /// finds it); the others are evaluated again.
  void gather_candidates() {
    const std::uint32_t pass = pass_;
    const std::uint32_t nv = static_cast<std::uint32_t>(m_.vertex_count());
    const std::uint32_t blocks = (nv + kBlock - 1) / kBlock;
    per_block_.resize(blocks);  // both kept between passes: no page faults for fresh memory each pass
    prev_block_.resize(blocks);
    per_block_.swap(prev_block_);
    for (auto& v : per_block_) v.clear();
    auto& per_block = per_block_;
    auto changed = [&](std::uint32_t x) { return pass == 0 || changed_at_[x] == pass - 1; };
    tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t b) {
      std::vector<std::uint32_t> ring;
      auto& out = per_block[b];
      const auto& old = prev_block_[b];
      std::size_t op = 0;
      const std::uint32_t end = std::min(nv, (b + 1) * kBlock);
      for (std::uint32_t a = b * kBlock; a < end; ++a) {
        ring.clear();
        for (std::uint32_t j = adj_start_[a]; j < adj_start_[a + 1]; ++j)
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t w = m_.faces[adj_[j]][k];
            if (w > a) ring.push_back(w);  // each edge once, from its lower end
          }
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
        while (op < old.size() && old[op].a < a) ++op;
        const bool a_changed = changed(a);
        for (const std::uint32_t w : ring) {
          if (!a_changed && !changed(w)) {
            while (op < old.size() && old[op].a == a && old[op].b < w) ++op;
            if (op < old.size() && old[op].a == a && old[op].b == w) {
              out.push_back(old[op]);
              continue;
            }
          }
          const Placement p = evaluate(a, w);
          out.push_back({sort_key(p.cost), float(error_deg(p.error, a, w)), a, w});
        }
      }
    });
    std::vector<std::size_t> at(blocks + 1, 0);
    for (std::uint32_t b = 0; b < blocks; ++b) at[b + 1] = at[b] + per_block[b].size();
    cands_.resize(at[blocks]);  // shrinking after the first pass: nothing to initialise
    tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t b) {
      std::copy(per_block[b].begin(), per_block[b].end(), cands_.begin() + std::ptrdiff_t(at[b]));
    });
    for (std::uint32_t p = 0; p < piece_faces_.size(); ++p)
      if (piece_faces_[p] > 0)
        cands_.push_back({sort_key(piece_cost_[p]), float(rms_deg(piece_cost_[p], piece_area_[p])), kRemovePiece, p});
  }

  static double key_cost(std::uint32_t key) {
    float f;
    std::memcpy(&f, &key, sizeof f);
    return f;
  }

  /// A quadric error (area x radians^2) as the RMS angle over `area`, degrees.
  static double rms_deg(double cost, double area) {
    return area > 0 ? std::sqrt(std::max(cost, 0.0) / area) * kRadToDeg : 0.0;
  }

  double error_deg(double cost, std::uint32_t u, std::uint32_t v) const {
    return rms_deg(cost, q_[u].area + q_[v].area);
  }

  Placement evaluate(std::uint32_t a, std::uint32_t b) const {
    Quadric q = q_[a];
    q += q_[b];
    std::uint32_t from = a, to = b;
    // The ends first (a half-edge collapse keeps positions exact where the
    // optimum is no better: corners stay corners), then the quadric's
    // optimum nearest the midpoint when it is clearly better. Differences below
    // `noise` (1e-6 rad RMS over the area) are rounding: they must not move
    // a vertex off an exact position.
    const double noise = 1e-12 * q.area;
    const double e_b = q.eval(m_.positions[b] - centre_), e_a = q.eval(m_.positions[a] - centre_);
    double best = e_b;
    glm::dvec3 best_p = m_.positions[b];
    if (e_a < best * (1.0 - 1e-9) - noise) best = e_a, best_p = m_.positions[a], from = b, to = a;  // keep a's place
    if (best > noise) {  // else nothing can be clearly better
      const glm::dvec3 mid = 0.5 * (m_.positions[a] - centre_ + (m_.positions[b] - centre_));
      glm::dvec3 p;
      if (!q.optimum_near(mid, opt_.placement_regularisation, p))
        p = mid;  // the optimum is never worse than the midpoint
      const double e = q.eval(p);
      if (e < best * (1.0 - 1e-9) - noise) best = e, best_p = p + centre_, from = a, to = b;
    }
    // Flat regions cost nothing: prefer short edges there, so that they
    // coarsen evenly instead of growing fans around a few vertices.
    const glm::dvec3 e = m_.positions[a] - m_.positions[b];
    return {std::max(best, 0.0) + tie_scale_ * glm::dot(e, e), std::max(best, 0.0), from, to, best_p};
  }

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
  bool valid(std::uint32_t u, std::uint32_t v, const glm::dvec3& p, Walk& walk) {
    const std::uint32_t* fu = adj_.data() + adj_start_[u];
    const std::uint32_t* fu_end = adj_.data() + adj_start_[u + 1];
    const std::uint32_t* fv = adj_.data() + adj_start_[v];
    const std::uint32_t* fv_end = adj_.data() + adj_start_[v + 1];
    const std::uint64_t seen = (walk.counter++ << 20) | walk.id, common_seen = (walk.counter++ << 20) | walk.id;
    // Vertices: the common neighbours of u and v are exactly the third
    // vertices of the faces on edge (u, v) (one on a border, two inside).
    std::size_t valence = 0;
    std::uint32_t opposite[2], dying[2] = {kNone, kNone};
    int n_opposite = 0;
    for (const std::uint32_t* f = fu; f != fu_end; ++f) {
      if (!face_alive_[*f]) continue;
      ++valence;
      const glm::uvec3 t = m_.faces[*f];
      const bool has_v = has_vertex(t, v);
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t w = t[k];
        if (w == u || w == v) continue;
        mark_[w] = seen;
        if (has_v) {
          if (n_opposite == 2) return false;  // three faces on the edge: non-manifold
          dying[n_opposite] = *f;
          opposite[n_opposite++] = w;
        }
      }
    }
    if (n_opposite == 0) return false;                                // not an edge
    if (n_opposite == 2 && opposite[0] == opposite[1]) return false;  // a doubled face on the edge
    std::size_t common = 0;
    for (const std::uint32_t* f = fv; f != fv_end; ++f) {
      if (!face_alive_[*f]) continue;
      ++valence;
      const glm::uvec3 t = m_.faces[*f];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t w = t[k];
        if (w != u && w != v && mark_[w] == seen) mark_[w] = common_seen, ++common;
      }
    }
    if (valence > kMaxValence) return false;  // keep fans bounded
    if (common != std::size_t(n_opposite)) return false;
    // Edges: with opposites x and y, faces (u, x, y) and (v, x, y) both
    // there would collapse onto one face (a tetrahedron's worth).
    if (n_opposite == 2) {
      auto has_face = [&](const std::uint32_t* b, const std::uint32_t* e, std::uint32_t w) {
        for (const std::uint32_t* f = b; f != e; ++f) {
          if (!face_alive_[*f]) continue;
          const glm::uvec3 t = m_.faces[*f];
          if (has_vertex(t, w) && has_vertex(t, opposite[0]) && has_vertex(t, opposite[1])) return true;
        }
        return false;
      };
      if (has_face(fu, fu_end, u) && has_face(fv, fv_end, v)) return false;
    }
    // Faces that stay: no flip, no degenerate one. The faces that take over
    // the dying ones' areas are judged by what they will stand for.
    std::uint32_t heir[2] = {kNone, kNone};
    for (int k = 0; k < n_opposite; ++k) heir[k] = survivor(u, v, opposite[k], dying);
    for (const std::uint32_t w : {u, v})
      for (const std::uint32_t* f = w == u ? fu : fv; f != (w == u ? fu_end : fv_end); ++f) {
        if (!face_alive_[*f]) continue;
        const glm::uvec3 t = m_.faces[*f];
        const bool has_u = has_vertex(t, u), has_v = has_vertex(t, v);
        if (has_u && has_v) continue;  // removed by the collapse
        const glm::dvec3 a0 = m_.positions[t.x], b0 = m_.positions[t.y], c0 = m_.positions[t.z];
        const glm::dvec3 n0 = glm::cross(b0 - a0, c0 - a0);
        auto pos = [&](std::uint32_t i) { return i == u || i == v ? p : m_.positions[i]; };
        const glm::dvec3 n1 = glm::cross(pos(t.y) - pos(t.x), pos(t.z) - pos(t.x));
        const double l0 = glm::dot(n0, n0), l1 = glm::dot(n1, n1);  // squared: no square roots in the hot loop
        if (!(l1 > 1e-24 * l0) || !(l1 > 0)) return false;          // degenerate
        if (l0 > 0 && turned_too_far(glm::dot(n0, n1), l0, l1)) return false;  // flipped
        glm::dvec3 ns(stands_for_[*f]);
        for (int k = 0; k < n_opposite; ++k)
          if (heir[k] == *f) ns += glm::dvec3(stands_for_[dying[k]]);
        if (turned_too_far(glm::dot(ns, n1), glm::dot(ns, ns), l1)) return false;  // turned from what it stands for
      }
    return true;
  }

  /// Faces around u move to v (keeping their index); the one or two on the
  /// edge die.
  /// Returns the faces removed (1 or 2).
  std::size_t collapse(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) {
    std::size_t removed = 0;
    // Provenance: each face on the edge merges into the face across its
    // other edge at u (else at v), which now covers its area.
    std::uint32_t dying[2] = {kNone, kNone};
    int n_dying = 0;
    for (std::uint32_t j = adj_start_[u]; j < adj_start_[u + 1] && n_dying < 2; ++j) {
      const glm::uvec3 t = m_.faces[adj_[j]];
      if (face_alive_[adj_[j]] && has_vertex(t, v)) dying[n_dying++] = adj_[j];
    }
    for (int d = 0; d < n_dying; ++d) {
      const glm::uvec3 t = m_.faces[dying[d]];
      const std::uint32_t x = t.x != u && t.x != v ? t.x : (t.y != u && t.y != v ? t.y : t.z);
      const std::uint32_t g = survivor(u, v, x, dying);
      merged_into_[dying[d]] = g == kNone ? kRemoved : g;  // nothing left around: gone, like a removed piece
      if (g != kNone) stands_for_[g] += stands_for_[dying[d]];
    }
    for (std::uint32_t j = adj_start_[u]; j < adj_start_[u + 1]; ++j) {
      const std::uint32_t f = adj_[j];
      if (!face_alive_[f]) continue;
      glm::uvec3& t = m_.faces[f];
      if (has_vertex(t, v)) {
        face_alive_[f] = 0;
        ++removed;
        // A collapse stays inside its piece; blocks of the parallel part
        // may share a piece.
        if (!piece_faces_.empty()) __atomic_sub_fetch(&piece_faces_[piece_of_[u]], 1, __ATOMIC_RELAXED);
      } else {
        for (int k = 0; k < 3; ++k)
          if (t[k] == u) t[k] = v;
      }
    }
    vert_alive_[u] = 0;
    m_.positions[v] = p;
    q_[v] += q_[u];
    changed_at_[v] = pass_;
    return removed;
  }

  /// The live face across edge (u, x), else across (v, x), else any live
  /// face around u or v that the collapse keeps; kNone when there is none.
  std::uint32_t survivor(std::uint32_t u, std::uint32_t v, std::uint32_t x, const std::uint32_t dying[2]) const {
    std::uint32_t any = kNone;
    for (const std::uint32_t w : {u, v})
      for (std::uint32_t j = adj_start_[w]; j < adj_start_[w + 1]; ++j) {
        const std::uint32_t g = adj_[j];
        if (!face_alive_[g] || g == dying[0] || g == dying[1]) continue;
        const glm::uvec3 t = m_.faces[g];
        if (has_vertex(t, x)) return g;
        if (any == kNone) any = g;
      }
    return any;
  }

  /// Debug builds: every live face has three distinct live vertices.
  void check_faces() const {
#ifndef NDEBUG
    for (const std::uint32_t f : live_) {
      const glm::uvec3 t = m_.faces[f];
      PANOPREP_CHECK(t.x != t.y && t.y != t.z && t.x != t.z);
      PANOPREP_CHECK(vert_alive_[t.x] && vert_alive_[t.y] && vert_alive_[t.z]);
    }
#endif
  }

  void compact(DecimateResult& r) {
    std::vector<std::uint32_t> remap(m_.vertex_count(), kNone);
    Mesh out;
    out.materials = std::move(m_.materials);
    for (const std::uint32_t f : live_) {
      glm::uvec3 t = m_.faces[f];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& r = remap[t[k]];
        if (r == kNone) {
          r = static_cast<std::uint32_t>(out.positions.size());
          out.positions.push_back(m_.positions[t[k]]);
          if (m_.has_normals()) out.normals.push_back(m_.normals[t[k]]);
          if (m_.has_uv0()) out.uv0.push_back(m_.uv0[t[k]]);
          if (m_.has_colors()) out.colors.push_back(m_.colors[t[k]]);
        }
        t[k] = r;
      }
      out.faces.push_back(t);
      out.face_source.push_back(m_.face_source[f]);
      if (m_.has_face_materials()) out.face_material.push_back(m_.face_material[f]);
    }
    provenance(r);
    m_ = std::move(out);
    PANOPREP_DCHECK_MESH(m_);
  }

  /// Every input face's output face (following merges), as lists per output
  /// face of the input faces' sources.
  void provenance(DecimateResult& r) {
    const std::size_t nf = merged_into_.size();
    std::vector<std::uint32_t> out_index(nf, kNone);
    for (std::size_t i = 0; i < live_.size(); ++i) out_index[live_[i]] = std::uint32_t(i);
    std::vector<std::uint32_t> root(nf);
    for (std::uint32_t f = 0; f < nf; ++f) {
      std::uint32_t g = f;
      while (merged_into_[g] != kNone && merged_into_[g] != kRemoved) g = merged_into_[g];
      root[f] = merged_into_[g] == kRemoved ? kNone : out_index[g];
      std::uint32_t h = f;  // path compression: later walks are short
      while (merged_into_[h] != kNone && merged_into_[h] != kRemoved && merged_into_[h] != g) {
        const std::uint32_t next = merged_into_[h];
        merged_into_[h] = g;
        h = next;
      }
    }
    Groups by_output = group_by(nf, live_.size(), [&](std::size_t f) { return root[f]; });
    for (std::uint32_t& f : by_output.items) f = m_.face_source[f];
    r.sources_start = std::move(by_output.start);
    r.sources = std::move(by_output.items);
  }

  Mesh& m_;
  const DecimateOptions& opt_;
  const bool trace_ = std::getenv("PANOPREP_DECIMATE_TRACE") != nullptr;  ///< a line a pass on stderr
  ViewingRegion viewing_;
  glm::dvec3 centre_{0.0};  ///< quadrics are of positions - centre_
  double cos_flip_ = 0, tie_scale_ = 0;
  std::vector<Quadric> q_;
  std::vector<glm::vec3> stands_for_;       ///< per face: the area-weighted normal of the input faces merged into it
  std::vector<std::uint32_t> merged_into_;  ///< per input face: the face it merged into, kNone, or kRemoved
  std::vector<char> face_alive_, vert_alive_, locked_;
  std::vector<std::uint32_t> live_;  ///< live faces, in index order
  std::size_t alive_ = 0;            ///< live faces during a pass
  std::vector<std::uint32_t> adj_start_, adj_, fill_;
  std::vector<Candidate> cands_, scratch_;
  std::vector<std::vector<Candidate>> per_block_, prev_block_;
  std::vector<std::uint32_t> changed_at_;  ///< per vertex: the last pass that moved it (or changed its quadric)
  std::uint32_t pass_ = 0;
  std::size_t rejected_ = 0;           ///< collapses the last pass tried and found invalid
  std::vector<std::uint64_t> mark_;    ///< per vertex: the mark of the valid() call that saw it
  std::vector<std::uint64_t> epochs_;  ///< per walk id (blocks, then the serial part): its mark counter
  std::vector<std::uint32_t> piece_of_, piece_faces_, piece_start_, piece_vertices_;
  std::vector<double> piece_area_, piece_cost_;
};

}  // namespace

DecimateResult decimate(Mesh& mesh, const DecimateOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  // Pieces welded where they only touch would hold the link condition
  // against every collapse at the shared vertices.
  const ManifoldSplit split = split_non_manifold_vertices(mesh);
  Decimator d(mesh, opt);
  if (std::getenv("PANOPREP_DECIMATE_TRACE"))
    std::fprintf(stderr, "setup %.1f ms\n",
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  DecimateResult r = d.run();
  r.vertices_split = split.vertices_split;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace meshprep
