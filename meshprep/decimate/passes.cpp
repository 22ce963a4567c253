// The passes of collapses: the ranking of every edge and piece, the
// parallel walks of blocks and the serial walk, the placement of each
// survivor, the checks a collapse must pass, and the collapse itself. One
// translation unit: the walks call placement and checks in their hot loop.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "meshprep/algo/group_by.h"
#include "meshprep/algo/radix_sort.h"
#include "meshprep/decimate/decimator.h"
#include "meshprep/util/check.h"
#include "meshprep/util/progress.h"

namespace meshprep::decimation {

DecimateResult Decimator::run() {
  DecimateResult r;
  r.input_faces = live_.size();
  r.stop = StopReason::NoValidCollapse;
  start_passes();
  // Faces removed toward the target (without one, the whole jumps at the
  // end). The target counts seen faces (counted_): all of them without
  // hidden sources.
  Progress progress("decimation", opt_.target_faces > 0 && counted_ > opt_.target_faces ? counted_ - opt_.target_faces
                                                                                        : live_.size());
  bool kept_last_piece = false;
  for (int round = 0;; ++round) {
    while (!target_met()) {
      const PassOutcome pass = run_pass(r.passes);
      if (pass.candidates == 0) break;
      r.max_error_deg = std::max(r.max_error_deg, pass.max_error);
      r.collapses += pass.collapses;
      r.pieces_removed += pass.pieces;
      kept_last_piece |= pass.kept_last_piece;
      if (opt_.target_faces > 0) progress.advance(pass.counted_removed);
      if (pass.collapses + pass.pieces == 0) {
        if (pass.over_limit) r.stop = StopReason::ErrorLimit;
        break;
      }
      ++r.passes;
    }
    if (round >= kRecheckRounds || !opt_.recheck_hidden || !has_hidden_) break;
    const std::size_t reseen = recheck_hidden();
    r.hidden_reseen += reseen;
    if (reseen == 0 || target_met()) break;
    r.stop = StopReason::NoValidCollapse;  // decided again by the passes
  }
  finish_stop(r, kept_last_piece);
  compact(r);
  r.output_faces = m_.face_count();
  return r;
}

void Decimator::start_passes() {
  touched_.assign(m_.vertex_count(), 0);
  mark_.assign(m_.vertex_count(), 0);
  PANOPREP_CHECK(2 * (m_.vertex_count() / kOwnBlock + 2) < kSerialWalk);
  // Mark counters: the primary blocks, the shifted blocks, then the serial part.
  epochs_.assign(2 * (m_.vertex_count() / kOwnBlock + 2) + 1, 1);
  changed_at_.assign(m_.vertex_count(), kNone);
  chain_next_.assign(m_.vertex_count(), kNone);
  chain_tail_.resize(m_.vertex_count());
}

std::size_t Decimator::recheck_hidden() {
  Mesh live;
  live.positions = m_.positions;
  std::vector<std::uint32_t> unseen;  // indices into live_
  for (std::size_t i = 0; i < live_.size(); ++i) {
    live.faces.push_back(m_.faces[live_[i]]);
    if (!seen_[live_[i]]) unseen.push_back(std::uint32_t(i));
  }
  if (unseen.empty()) return 0;
  live.face_source.resize(live.faces.size());
  std::iota(live.face_source.begin(), live.face_source.end(), 0u);
  const std::vector<char> now = opt_.recheck_hidden(live);
  PANOPREP_CHECK(now.size() == live.faces.size());
  std::size_t reseen = 0;
  for (const std::uint32_t i : unseen) {
    if (!now[i]) continue;
    const std::uint32_t f = live_[i];
    seen_[f] = 1;
    ++counted_, ++reseen;
    if (!piece_seen_.empty()) ++piece_seen_[piece_of_[m_.faces[f].x]];
  }
  return reseen;
}

bool Decimator::target_met() const { return opt_.target_faces > 0 && counted_ <= opt_.target_faces; }

void Decimator::finish_stop(DecimateResult& r, bool kept_last_piece) const {
  if (target_met()) {
    r.stop = StopReason::TargetReached;
    // A collapse removes one or two faces; more below the target was a
    // whole piece, whose removal cost less than any collapse left.
    if (counted_ + 1 < opt_.target_faces) r.passed_by = opt_.target_faces - counted_;
  } else if (kept_last_piece && r.stop == StopReason::NoValidCollapse) {
    r.last_piece_kept = true;
  }
}

PassOutcome Decimator::run_pass(std::size_t index) {
  PassTimes times;
  if (index > 0) build_adjacency();  // the first pass has the constructor's
  times.adjacency = times.lap();
  pass_ = static_cast<std::uint32_t>(index);
  gather_candidates();
  times.candidates = times.lap();
  PassOutcome out;
  out.candidates = cands_.size();
  if (cands_.empty()) return out;
  radix_sort(cands_, scratch_, [](const Candidate& c) { return c.key; });
  const PassGoal goal = pass_goal();
  reset_pass_marks();
  times.sort = times.lap();

  // The parallel part, then what it left to the shifted blocks and to the
  // serial walk, which then goes on in ranking order.
  Walk serial;
  std::vector<std::uint32_t> deferred;
  const std::size_t split = parallel_rounds(goal, serial, deferred);
  std::sort(deferred.begin(), deferred.end());
  const std::size_t left_by_blocks = deferred.size();
  // As much of what reached across blocks as cannot pass the target.
  const std::size_t shifted_room =
      opt_.target_faces > 0 ? std::min(deferred.size(), (counted_ - opt_.target_faces) / 2) : deferred.size();
  if (shifted_room >= kMinRound) shifted_part(deferred, shifted_room, serial);
  times.parallel = times.lap();
  serial_walk(goal, split, deferred, serial);

  out.max_error = serial.max_error;
  out.collapses = serial.collapses;
  out.pieces = serial.pieces;
  out.kept_last_piece = serial.kept_last_piece;
  out.over_limit = serial.over_limit;
  out.counted_removed = goal.counted_before - counted_;
  rejected_ = serial.tried - serial.collapses;
  drop_dead_faces();
  if (trace_) {
    times.rest = times.lap();
    trace_pass(index, goal, serial, left_by_blocks, deferred.size(), times);
  }
  return out;
}

PassGoal Decimator::pass_goal() {
  PassGoal g;
  g.alive_before = live_.size();
  g.counted_before = counted_;
  g.faces = opt_.target_faces > 0 ? g.counted_before - opt_.target_faces : g.alive_before;
  const std::size_t edge_goal = g.faces / 2;  // an interior collapse removes two faces
  // The goal's rank counts past the collapses the last pass found
  // invalid: near the end they are the cheapest, and ranked first again.
  const std::size_t rank = edge_goal + rejected_;
  key_goal_ = opt_.target_faces > 0 && rank < cands_.size() ? sort_key(kPassErrorBound * key_cost(cands_[rank].key))
                                                            : 0xffffffffu;
  g.key_end = std::upper_bound(cands_.begin(), cands_.end(), key_goal_,
                               [](std::uint32_t k, const Candidate& c) { return k < c.key; }) -
              cands_.begin();
  return g;
}

void Decimator::reset_pass_marks() {
  std::fill(touched_.begin(), touched_.end(), 0);
  std::fill(chain_next_.begin(), chain_next_.end(), kNone);
  std::iota(chain_tail_.begin(), chain_tail_.end(), 0u);  // every chain is its vertex alone
}

std::size_t Decimator::parallel_rounds(const PassGoal& goal, Walk& serial, std::vector<std::uint32_t>& deferred) {
  // In rounds over the ranking: each candidate of a round is taken by the
  // block of vertices it lies in, in ranking order, when it reads and
  // writes only that block's vertices and faces; the others (and piece
  // removals) wait. A round has at most half as many candidates as faces
  // are still to go: it cannot pass the target.
  std::size_t split = 0;
  while (split < goal.key_end) {
    const std::size_t room = opt_.target_faces > 0 ? (counted_ - opt_.target_faces) / 2 : goal.key_end;
    if (room < kMinRound) break;
    const std::size_t end = std::min(goal.key_end, split + room);
    for (Walk& w : parallel_part(split, end)) {
      alive_ -= w.removed_faces;
      counted_ -= w.removed_counted;
      deferred.insert(deferred.end(), w.deferred.begin(), w.deferred.end());
      serial.add(w);
    }
    split = end;
  }
  return split;
}

void Decimator::serial_walk(const PassGoal& goal, std::size_t split, const std::vector<std::uint32_t>& deferred,
                            Walk& serial) {
  serial.id = kSerialWalk;
  serial.counter = epochs_.back();
  auto take_serial = [&](std::size_t ci) {
    const Candidate& c = cands_[ci];
    if (target_met()) return false;
    const std::size_t removed = opt_.target_faces > 0 ? goal.counted_before - counted_ : goal.alive_before - alive_;
    if (c.key > key_goal_ && removed > goal.faces / 10) return false;
    take(c, std::uint32_t(ci), serial, 0, 0xffffffffu);
    alive_ -= serial.removed_faces;
    counted_ -= serial.removed_counted;
    serial.removed_faces = serial.removed_counted = 0;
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
}

void Decimator::drop_dead_faces() {
  live_.erase(std::remove_if(live_.begin(), live_.end(), [&](std::uint32_t f) { return !face_alive_[f]; }),
              live_.end());
  PANOPREP_DCHECK(live_.size() == alive_);
  PANOPREP_DCHECK(counted_ == std::size_t(std::count_if(live_.begin(), live_.end(),
                                                        [&](std::uint32_t f) { return seen_[f] != 0; })));
  check_faces();
}

void Decimator::trace_pass(std::size_t index, const PassGoal& goal, const Walk& serial, std::size_t left_by_blocks,
                           std::size_t left_by_shifted, const PassTimes& t) const {
  std::fprintf(stderr,
               "pass %zu: %zu -> %zu faces, %zu candidates, %zu scanned, %zu tried, %zu done, %zu waited for the "
               "shifted blocks, %zu of them for the serial part; adjacency %.1f ms, candidates %.1f ms, sort %.1f "
               "ms, parallel %.1f ms, rest %.1f ms\n",
               index, goal.alive_before, alive_, cands_.size(), serial.scanned, serial.tried,
               serial.collapses + serial.pieces, left_by_blocks, left_by_shifted, 1e3 * t.adjacency, 1e3 * t.candidates,
               1e3 * t.sort, 1e3 * t.parallel, 1e3 * t.rest);
}

template <class Index>
std::vector<Walk> Decimator::walk_blocks(std::size_t n, Index index, std::uint32_t shift, std::uint32_t first_id) {
  const std::uint32_t nv = static_cast<std::uint32_t>(m_.vertex_count());
  const std::uint32_t blocks = (nv + shift + kOwnBlock - 1) / kOwnBlock;
  const Groups by_block = group_by(n, blocks + 1, [&](std::size_t i) {
    const Candidate& c = cands_[index(i)];
    return c.a == kRemovePiece ? blocks : (c.a + shift) / kOwnBlock;
  });
  std::vector<Walk> walks(blocks + 1);
  tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t b) {
    Walk& w = walks[b];
    w.id = first_id + b, w.counter = epochs_[first_id + b], w.shifted = shift > 0;
    const std::uint32_t lo = b * kOwnBlock < shift ? 0 : b * kOwnBlock - shift,
                        hi = std::min(nv, (b + 1) * kOwnBlock - shift);
    const std::uint32_t* items = by_block.items.data() + by_block.start[b];
    const std::size_t m = by_block.start[b + 1] - by_block.start[b];
    for (std::size_t k = 0; k < m; ++k) {
      if (k + 8 < m) prefetch(cands_[index(items[k + 8])]);
      const std::uint32_t ci = static_cast<std::uint32_t>(index(items[k]));
      take(cands_[ci], ci, w, lo, hi);
    }
    epochs_[first_id + b] = w.counter;
  });
  for (std::uint32_t k = by_block.start[blocks]; k < by_block.start[blocks + 1]; ++k)
    walks[blocks].deferred.push_back(static_cast<std::uint32_t>(index(by_block.items[k])));
  return walks;
}

std::vector<Walk> Decimator::parallel_part(std::size_t begin, std::size_t end) {
  return walk_blocks(
      end - begin, [begin](std::size_t i) { return begin + i; }, 0, 0);
}

void Decimator::shifted_part(std::vector<std::uint32_t>& deferred, std::size_t count, Walk& total) {
  const std::uint32_t primary = static_cast<std::uint32_t>((m_.vertex_count() + kOwnBlock - 1) / kOwnBlock);
  const std::vector<Walk> walks = walk_blocks(
      count, [&](std::size_t i) { return deferred[i]; }, kHalfBlock, primary);  // ids after the primary blocks'
  std::vector<std::uint32_t> left(deferred.begin() + std::ptrdiff_t(count), deferred.end());
  for (const Walk& w : walks) {
    alive_ -= w.removed_faces;
    counted_ -= w.removed_counted;
    left.insert(left.end(), w.deferred.begin(), w.deferred.end());
    total.add(w);
  }
  std::sort(left.begin(), left.end());
  deferred.swap(left);
}

bool Decimator::reach_inside(std::uint32_t a, std::uint32_t b, std::uint32_t lo, std::uint32_t hi, Walk& w) const {
  faces_at(a, w.fu);
  faces_at(b, w.fv);
  for (const auto* list : {&w.fu, &w.fv})
    for (const std::uint32_t f : *list) {
      const glm::uvec3 t = m_.faces[f];
      if (t.x < lo || t.x >= hi || t.y < lo || t.y >= hi || t.z < lo || t.z >= hi) return false;
    }
  return true;
}

void Decimator::take(const Candidate& c, std::uint32_t ci, Walk& w, std::uint32_t lo, std::uint32_t hi) {
  const bool block = w.id != kSerialWalk;
  ++w.scanned;
  if (c.a == kRemovePiece) {
    if (block) return w.deferred.push_back(ci);
    const std::uint32_t piece = c.b;
    if (piece_faces_[piece] == 0) return;
    // Never the last piece, nor the last seen faces (what stands for
    // hidden ones only is dropped at the end): an empty mesh is no answer
    // to any budget, so the result stays above the target instead, and
    // says why.
    if (piece_faces_[piece] >= alive_ || piece_seen_[piece] >= counted_) {
      w.kept_last_piece = true;
      return;
    }
    // A piece no viewer sees moves nothing seen: no limit, no error.
    const bool seen = piece_seen_[piece] > 0 || !has_hidden_;
    if (seen && c.error_deg > opt_.max_error_deg) {
      w.over_limit = true;
      return;
    }
    w.removed_faces += remove_piece(piece, w.removed_counted);
    if (seen) w.max_error = std::max(w.max_error, double(c.error_deg));
    ++w.pieces;
    return;
  }
  if (c.a < lo || c.b >= hi) return w.deferred.push_back(ci);  // a < b
  // An end absorbed by a collapse of this pass: the edge is now another
  // one, ranked in the next pass (an end removed with its piece: no edge
  // at all). A survivor may collapse again, at its new price (its ranking
  // is stale), when that is under the pass's bound and near its place in
  // the ranking: with one collapse a vertex a pass, passes ended where
  // neighbours locked each other, not where the errors rose.
  if (!vert_alive_[c.a] || !vert_alive_[c.b]) return;
  const bool stale = touched_[c.a] || touched_[c.b];
  // With hidden faces the limit is on the error as seen, known once the
  // placement is (below).
  if (!has_hidden_ && !stale && c.error_deg > opt_.max_error_deg) {
    w.over_limit = true;
    return;
  }
  if (w.shifted ? !reach_inside(c.a, c.b, lo, hi, w) : block && !(inside_[c.a] && inside_[c.b]))
    return w.deferred.push_back(ci);
  const bool have_faces = w.shifted;        // reach_inside() found the faces at a and b (w.fu, w.fv)
  const Placement pl = evaluate(c.a, c.b);  // as in the ranking: the same arithmetic, the same answer
  double err = c.error_deg;
  if (stale) {
    if (sort_key(pl.cost) > key_goal_ || pl.cost > kRepriceBound * key_cost(c.key)) return;
    err = error_deg(pl.error, c.a, c.b);
  }
  // What a viewer sees move: collapses among hidden faces only are free of
  // the limit and report nothing.
  if (has_hidden_) err = seen_error_deg(pl.u, pl.v, pl.target);
  if (err > opt_.max_error_deg) {
    if (!stale) w.over_limit = true;
    return;
  }
  ++w.tried;
  if (have_faces && pl.u != c.a) std::swap(w.fu, w.fv);  // valid() wants u's first
  if (!valid(pl.u, pl.v, pl.target, w, have_faces)) return;
  touched_[c.a] = touched_[c.b] = 1;
  w.removed_faces += collapse(pl.u, pl.v, pl.target, w, w.removed_counted);
  w.max_error = std::max(w.max_error, err);
  ++w.collapses;
}

void Decimator::prefetch(const Candidate& n) const {
  if (n.a == kRemovePiece) return;
  __builtin_prefetch(&touched_[n.a]), __builtin_prefetch(&touched_[n.b]);
  __builtin_prefetch(&adj_start_[n.a]), __builtin_prefetch(&adj_start_[n.b]);
  __builtin_prefetch(&q_[n.a]), __builtin_prefetch(&q_[n.b]);
  __builtin_prefetch(&m_.positions[n.a]), __builtin_prefetch(&m_.positions[n.b]);
}

std::size_t Decimator::remove_piece(std::uint32_t p, std::size_t& counted) {
  std::size_t removed = 0;
  // The adjacency is this pass's: it lists every live face of the piece at
  // some vertex of it, dead or alive, even after collapses in the piece
  // this pass (they move faces from a vertex to another of the same piece,
  // keeping their index, and make none), so a piece that collapses in
  // every pass can still be removed in one.
  for (std::uint32_t i = piece_start_[p]; i < piece_start_[p + 1]; ++i) {
    const std::uint32_t v = piece_vertices_[i];
    for (std::uint32_t j = adj_start_[v]; j < adj_start_[v + 1]; ++j)
      if (face_alive_[adj_[j]]) {
        face_alive_[adj_[j]] = 0;
        merged_into_[adj_[j]] = kRemoved;
        ++removed;
        counted += seen_[adj_[j]];
      }
    vert_alive_[v] = 0;
    touched_[v] = 1;
  }
  piece_faces_[p] = piece_seen_[p] = 0;
  return removed;
}

void Decimator::gather_candidates() {
  const std::uint32_t pass = pass_;
  const std::uint32_t nv = static_cast<std::uint32_t>(m_.vertex_count());
  const std::uint32_t blocks = (nv + kBlock - 1) / kBlock;
  per_block_.resize(blocks);  // both kept between passes: no page faults for fresh memory each pass
  prev_block_.resize(blocks);
  per_block_.swap(prev_block_);
  // Room for each block's edges, reserved here on the calling thread,
  // whose heap has the pages the reader freed: grown by the workers, the
  // lists faulted in fresh pages of their own heaps (this halved the page
  // faults of a 400k-face decimation). Each face at a vertex gives it two
  // edges and each edge is listed at its lower end: about one a face at
  // the block's vertices (more is rare, and grows the list).
  for (std::uint32_t b = 0; b < blocks; ++b) {
    per_block_[b].clear();
    per_block_[b].reserve(adj_start_[std::min(nv, (b + 1) * kBlock)] - adj_start_[b * kBlock]);
  }
  auto& per_block = per_block_;
  auto changed = [&](std::uint32_t x) { return pass == 0 || changed_at_[x] == pass - 1; };
  inside_.resize(nv);
  tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t b) {
    std::vector<std::uint32_t> ring;
    auto& out = per_block[b];
    const auto& old = prev_block_[b];
    std::size_t op = 0;
    const std::uint32_t end = std::min(nv, (b + 1) * kBlock);
    for (std::uint32_t a = b * kBlock; a < end; ++a) {
      ring.clear();
      const std::uint32_t own = a / kOwnBlock;
      bool inside = true;
      const bool a_changed = changed(a);
      bool same = !a_changed && vert_alive_[a];
      for (std::uint32_t j = adj_start_[a]; j < adj_start_[a + 1]; ++j)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t w = m_.faces[adj_[j]][k];
          inside &= w / kOwnBlock == own;
          same &= w == a || !changed(w);
          if (w > a) ring.push_back(w);  // each edge once, from its lower end
        }
      inside_[a] = inside;
      while (op < old.size() && old[op].a < a) ++op;
      // Nothing at a or around it moved since the last pass: its edges are
      // the same ones, with the same rankings. (A face at a changes or dies
      // only in a collapse that leaves a vertex of it changed, or with its
      // piece, which kills a too.)
      if (same && !ring.empty()) {
        for (; op < old.size() && old[op].a == a; ++op) out.push_back(old[op]);
        continue;
      }
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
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
    if (piece_faces_[p] > 0) cands_.push_back({sort_key(piece_cost_[p]), float(piece_error_deg_[p]), kRemovePiece, p});
}

Placement Decimator::evaluate(std::uint32_t a, std::uint32_t b) const {
  Quadric q = q_[a];
  q += q_[b];
  std::uint32_t from = a, to = b;
  // The ends first (a half-edge collapse keeps positions exact where the
  // optimum is no better: corners stay corners), then the quadric's
  // optimum nearest the midpoint when it is clearly better. Differences below
  // `noise` are rounding: they must not move a vertex off an exact position.
  const double noise = kRoundingCost * q.area;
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
  const double err = angle_cost(best, q.area);
  return {err + tie_scale_ * glm::dot(e, e), err, from, to, best_p};
}

bool Decimator::valid(std::uint32_t u, std::uint32_t v, const glm::dvec3& p, Walk& walk, bool have_faces) {
  if (!have_faces) {
    faces_at(u, walk.fu);
    faces_at(v, walk.fv);
  }
  const std::uint32_t* fu = walk.fu.data();
  const std::uint32_t* fu_end = fu + walk.fu.size();
  const std::uint32_t* fv = walk.fv.data();
  const std::uint32_t* fv_end = fv + walk.fv.size();
  const std::uint64_t seen = (walk.counter++ << 20) | walk.id, common_seen = (walk.counter++ << 20) | walk.id;
  // Vertices: the common neighbours of u and v are exactly the third
  // vertices of the faces on edge (u, v) (one on a border, two inside).
  if (walk.fu.size() + walk.fv.size() > kMaxValence) return false;  // keep fans bounded (faces on the edge twice)
  std::uint32_t opposite[2], dying[2] = {kNone, kNone};
  int n_opposite = 0;
  for (const std::uint32_t* f = fu; f != fu_end; ++f) {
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
    const glm::uvec3 t = m_.faces[*f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t w = t[k];
      if (w != u && w != v && mark_[w] == seen) mark_[w] = common_seen, ++common;
    }
  }
  if (common != std::size_t(n_opposite)) return false;
  // Edges: with opposites x and y, faces (u, x, y) and (v, x, y) both
  // there would collapse onto one face (a tetrahedron's worth).
  if (n_opposite == 2) {
    auto has_face = [&](const std::uint32_t* b, const std::uint32_t* e, std::uint32_t w) {
      for (const std::uint32_t* f = b; f != e; ++f) {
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
  for (int k = 0; k < n_opposite; ++k) heir[k] = survivor(walk, opposite[k], dying);
  for (const std::uint32_t w : {u, v})
    for (const std::uint32_t* f = w == u ? fu : fv; f != (w == u ? fu_end : fv_end); ++f) {
      const glm::uvec3 t = m_.faces[*f];
      const bool has_u = has_vertex(t, u), has_v = has_vertex(t, v);
      if (has_u && has_v) continue;  // removed by the collapse
      const glm::dvec3 a0 = m_.positions[t.x], b0 = m_.positions[t.y], c0 = m_.positions[t.z];
      const glm::dvec3 n0 = glm::cross(b0 - a0, c0 - a0);
      auto pos = [&](std::uint32_t i) { return i == u || i == v ? p : m_.positions[i]; };
      const glm::dvec3 n1 = glm::cross(pos(t.y) - pos(t.x), pos(t.z) - pos(t.x));
      const double l0 = glm::dot(n0, n0), l1 = glm::dot(n1, n1);             // squared: no square roots in the hot loop
      if (!(l1 > 1e-24 * l0) || !(l1 > 0)) return false;                     // degenerate
      if (l0 > 0 && turned_too_far(glm::dot(n0, n1), l0, l1)) return false;  // flipped
      glm::dvec3 ns(stands_for_[*f]);
      for (int k = 0; k < n_opposite; ++k)
        if (heir[k] == *f) ns += glm::dvec3(stands_for_[dying[k]]);
      if (turned_too_far(glm::dot(ns, n1), glm::dot(ns, ns), l1)) return false;  // turned from what it stands for
    }
  walk.n_dying = n_opposite;
  for (int k = 0; k < n_opposite; ++k) walk.dying[k] = dying[k], walk.heir[k] = heir[k];
  return true;
}

std::size_t Decimator::collapse(std::uint32_t u, std::uint32_t v, const glm::dvec3& p, const Walk& w,
                                std::size_t& counted) {
  std::size_t removed = 0;
  // Provenance: each face on the edge merges into the face across its
  // other edge at u (else at v), which now covers its area (valid() found
  // both), and makes it seen when it was. A seen face leaves the target's
  // count only where its heir was seen already (or there is none).
  for (int d = 0; d < w.n_dying; ++d) {
    const std::uint32_t g = w.heir[d], f = w.dying[d];
    merged_into_[f] = g == kNone ? kRemoved : g;  // nothing left around: gone, like a removed piece
    if (g != kNone) stands_for_[g] += stands_for_[f];
    if (seen_[f]) {
      if (g == kNone || seen_[g]) {
        ++counted;
        if (!piece_seen_.empty()) __atomic_sub_fetch(&piece_seen_[piece_of_[u]], 1, __ATOMIC_RELAXED);
      } else {
        seen_[g] = 1;  // the same piece: its count stays
      }
    }
  }
  for (const std::uint32_t f : w.fu) {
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
  chain_next_[chain_tail_[v]] = u;  // u's lists hold faces of v now
  chain_tail_[v] = chain_tail_[u];
  m_.positions[v] = p;
  if (has_hidden_ && (seen_slot_[u] != kNone || seen_slot_[v] != kNone)) {
    // v now stands for what both stood for; u's slot is free to take.
    Quadric seen = seen_quadric(v);
    seen += seen_quadric(u);
    const std::uint32_t slot = seen_slot_[v] != kNone ? seen_slot_[v] : seen_slot_[u];
    seen_q_[slot] = seen;
    seen_slot_[v] = slot;
  }
  q_[v] += q_[u];
  changed_at_[v] = pass_;
  return removed;
}

std::uint32_t Decimator::survivor(const Walk& w, std::uint32_t x, const std::uint32_t dying[2]) const {
  std::uint32_t any = kNone;
  for (const auto* list : {&w.fu, &w.fv})
    for (const std::uint32_t g : *list) {
      if (g == dying[0] || g == dying[1]) continue;
      const glm::uvec3 t = m_.faces[g];
      if (has_vertex(t, x)) return g;
      if (any == kNone) any = g;
    }
  return any;
}

}  // namespace meshprep::decimation
