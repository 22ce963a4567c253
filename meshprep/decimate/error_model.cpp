// The error model: each vertex's quadric (its faces' planes weighted by
// area / D^2, the planes of open borders and contour edges at it) and the
// connected pieces, with the cost of removing each whole.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include <glm/gtc/constants.hpp>

#include "meshprep/algo/group_by.h"
#include "meshprep/decimate/decimator.h"
#include "meshprep/decimate/manifold.h"
#include "meshprep/stats.h"
#include "meshprep/util/timer.h"

namespace meshprep::decimation {

Decimator::Decimator(Mesh& m, const DecimateOptions& opt) : m_(m), opt_(opt) {
  const std::size_t nf = m.face_count();
  face_alive_.assign(nf, 1);
  live_.resize(nf);
  for (std::uint32_t f = 0; f < nf; ++f) live_[f] = f;
  // Pieces welded where they only touch would hold the link condition
  // against every collapse at the shared vertices: split them first, with
  // the adjacency the error model needs anyway.
  const meshprep::Timer t_split;
  build_adjacency();
  split_ = split_non_manifold_vertices(m_, {adj_start_, adj_.data()});
  if (split_.vertices_added > 0) build_adjacency();
  if (trace_) std::fprintf(stderr, "split %zu vertices, %.1f ms\n", split_.vertices_split, 1e3 * t_split.seconds());
  vert_alive_.assign(m.vertex_count(), 1);
  const Box3 bounds = m.bounds();
  viewing_ = opt.viewing.empty() ? ViewingRegion::around(bounds) : opt.viewing;
  point_viewer_area_ = opt.point_viewer_area;
  if (point_viewer_area_ < 0) {
    // The mean footprint of the walk volumes (their two largest sides: they
    // are thin in height, whichever axis is up) over 9 pi.
    double footprint = 0;
    for (const auto& [lo, hi] : viewing_.boxes) {
      glm::dvec3 e = glm::max(hi - lo, glm::dvec3(0.0));
      std::sort(&e[0], &e[0] + 3);
      footprint += e[1] * e[2];
    }
    point_viewer_area_ =
        viewing_.boxes.empty() ? 0.0 : footprint / double(viewing_.boxes.size()) / (9.0 * glm::pi<double>());
  }
  // Quadrics are of positions about the centre of the bounds: of absolute
  // positions far from the origin (|p|^2 ~ 1e11 at 500 km) they lose the
  // digits that rank small collapses. Positions themselves stay as they
  // are (what does not move keeps its exact input value).
  centre_ = bounds.center();
  cos_flip_ = std::cos(opt.max_normal_turn_deg / kRadToDeg);
  // The tie-break of edges that cost nothing (flat parts) is in the costs'
  // units (area x radians^2, so m^2) and far below any error that matters
  // (1e-9 rad RMS): a millimetre model and a kilometre one rank alike. (It
  // was 1e-14 / diagonal^2 x length^2: without units, so at 1e-3 scale it
  // outweighed real errors and changed the result; tested.)
  tie_scale_ = 1e-18;
  if (!opt.hidden_sources.empty()) {
    std::size_t n_hidden = 0;
    for (std::uint32_t f = 0; f < nf; ++f) n_hidden += hidden(f);
    has_hidden_ = n_hidden > 0 && n_hidden < nf;
  }
  const meshprep::Timer t0;
  build_quadrics();
  const double quadric_ms = 1e3 * t0.seconds();
  if (!opt_.remove_pieces)
    piece_faces_.clear();  // no piece is a candidate (the passes count faces only when there are pieces)
  if (trace_) std::fprintf(stderr, "quadrics (with the pieces and their prices) %.1f ms\n", quadric_ms);
  // A face is judged against the surface it stands for (stands_for_: the
  // area-weighted normal of the input faces merged into it), so turns
  // cannot add up to a fold over many collapses.
  merged_into_.assign(nf, kNone);
  seen_.resize(nf);
  for (std::uint32_t f = 0; f < nf; ++f) seen_[f] = !hidden(f) || in_margin(f);
  counted_ = static_cast<std::size_t>(std::count(seen_.begin(), seen_.end(), char(1)));
  if (counted_ == 0 && nf > 0) {  // nothing seen: nothing to drop, every face counts
    all_hidden_ = true;
    std::fill(seen_.begin(), seen_.end(), char(1));
    counted_ = nf;
  }
  // No piece removal leaves nothing seen (the drop at the end would empty
  // the mesh).
  piece_seen_.assign(piece_faces_.size(), 0);
  if (!piece_seen_.empty())
    for (std::uint32_t f = 0; f < nf; ++f) piece_seen_[piece_of_[m_.faces[f].x]] += seen_[f];
}

Decimator::Weight Decimator::weight_at(const glm::dvec3& p) const {
  const double floor2 = opt_.min_view_distance * opt_.min_view_distance;
  if (!(point_viewer_area_ > 0)) return {1.0 / std::max(viewing_.distance2(p), floor2), 1.0};
  const ViewingRegion::Reach r = viewing_.reach(p, floor2);
  return {1.0 / r.nearest2, 1.0 + point_viewer_area_ * r.nearest2 * r.point_sum};
}

void Decimator::build_quadrics() {
  // No contour planes: no eyes to test faces against.
  const ContourEyes eyes(opt_.contour_weight > 0 ? viewing_ : ViewingRegion{}, opt_.contour_eye_spacing);
  const std::uint32_t nv = static_cast<std::uint32_t>(m_.vertex_count());
  const std::uint32_t nf = static_cast<std::uint32_t>(m_.face_count());
  alive_ = nf;  // the adjacency is the constructor's
  struct Plane {
    glm::dvec3 n;
    double d, w;
  };
  std::vector<Plane> plane(nf);
  std::vector<double> area(nf);         ///< 0: a degenerate face, left out
  std::vector<Weight> face_weight(nf);  ///< weight_at() its centroid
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
        area[f] = 0, face_weight[f] = {0, 0};
        continue;
      }
      const glm::dvec3 u = n / len;
      face_weight[f] = weight_at((a + b + c) / 3.0);
      if (hidden(f)) face_weight[f].importance *= kHiddenWeight;
      plane[f] = {u, -glm::dot(u, a - centre_), 0.5 * len * face_weight[f].inv_d2 * face_weight[f].importance};
      area[f] = 0.5 * len;
      if (!facing.empty()) eyes.facing(n, a, &facing[f * words]);
    }
  });
  const std::vector<std::uint32_t> face_piece = find_pieces(area);
  if (opt_.remove_pieces) price_pieces(face_piece, area, face_weight);
  std::vector<double> contour_weight(piece_weight_.size());  // per piece (kThinContourPower)
  for (std::size_t p = 0; p < piece_weight_.size(); ++p)
    contour_weight[p] = opt_.contour_weight * std::pow(piece_weight_[p], kThinContourPower);
  q_.assign(nv, Quadric{});
  // With hidden faces, each vertex at one also keeps the seen faces' part
  // of its quadric (seen_quadric), in a slot of its own.
  std::vector<char> face_hidden;
  std::atomic<std::uint32_t> slots{0};
  seen_slot_.assign(has_hidden_ ? nv : 0, kNone);
  if (has_hidden_) {
    face_hidden.resize(nf);
    std::vector<char> at_hidden(nv, 0);
    for (std::uint32_t f = 0; f < nf; ++f)
      if ((face_hidden[f] = hidden(f)))
        for (int k = 0; k < 3; ++k) at_hidden[m_.faces[f][k]] = 1;
    seen_q_.resize(static_cast<std::size_t>(std::count(at_hidden.begin(), at_hidden.end(), char(1))));
  }
  const std::uint32_t blocks = (nv + kBlock - 1) / kBlock;
  std::vector<std::size_t> edge_planes(blocks, 0);
  tbb::parallel_for(std::uint32_t(0), blocks, [&](std::uint32_t blk) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> ring;  // (neighbour, face)
    std::size_t& count = edge_planes[blk];
    for (std::uint32_t x = blk * kBlock; x < std::min(nv, (blk + 1) * kBlock); ++x) {
      Quadric qx, qs;  // all of it, and the seen faces' part (has_hidden_)
      bool at_hidden = false;
      auto add = [&](const Quadric& q, bool hidden_only) {
        qx += q;
        if (!has_hidden_) return;
        if (hidden_only)
          at_hidden = true;
        else
          qs += q;
      };
      ring.clear();
      if (piece_of_[x] == kNone) continue;  // in no face
      const double weight = piece_weight_[piece_of_[x]], contour_w = contour_weight[piece_of_[x]];
      for (std::uint32_t j = adj_start_[x]; j < adj_start_[x + 1]; ++j) {
        const std::uint32_t f = adj_[j];
        const Plane& pl = plane[f];
        if (!(area[f] > 0)) continue;
        // The piece's weight scales the area too: errors stay angles (RMS
        // over the area), only their rank against other pieces changes.
        // (Border planes are not weighted and contour planes by its square
        // root, kThinContourPower: a thin piece's reported angle counts them
        // at 1 / weight and 1 / sqrt(weight).)
        Quadric q = Quadric::plane(pl.n, pl.d, pl.w * weight);
        q.area = area[f] * weight * face_weight[f].importance;
        add(q, has_hidden_ && face_hidden[f]);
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
            const Weight at = weight_at(0.5 * (a + b));
            const double w = opt_.border_weight * el * el * at.inv_d2 * at.importance;
            add(Quadric::plane(n, -glm::dot(n, a - centre_), w), has_hidden_ && face_hidden[ring[i].second]);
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
              const double w = eyes.weight[ei] * contour_w * el * el / (D * D);
              add(Quadric::plane(n, -glm::dot(n, a - centre_), w), has_hidden_ && face_hidden[f1] && face_hidden[f2]);
              ++count;
            }
        }
        i = j;
      }
      q_[x] = qx;
      if (at_hidden) {
        const std::uint32_t slot = slots.fetch_add(1, std::memory_order_relaxed);
        seen_q_[slot] = qs;  // slots go to vertices in any order: each holds its own vertex's sums
        seen_slot_[x] = slot;
      }
    }
  });
  PANOPREP_DCHECK(slots.load() <= seen_q_.size());
  std::size_t n_edge_planes = 0;
  for (const std::size_t c : edge_planes) n_edge_planes += c;
  if (trace_) std::fprintf(stderr, "%zu edge planes, %zu viewpoints for contours\n", n_edge_planes / 2, eyes.size());
}

std::vector<std::uint32_t> Decimator::find_pieces(const std::vector<double>& face_area) {
  const std::size_t nv = m_.vertex_count();
  std::size_t pieces = 0;
  const std::vector<std::uint32_t> face_piece = face_pieces(m_.faces, nv, {}, &pieces);
  const std::uint32_t n = static_cast<std::uint32_t>(pieces);
  piece_of_.assign(nv, kNone);  // unreferenced vertices are in no piece
  piece_faces_.assign(n, 0);
  std::vector<double> piece_area(n, 0.0);  // for the thickness
  piece_box_.assign(n, Box3{});
  for (std::size_t f = 0; f < m_.face_count(); ++f) {
    const glm::uvec3 t = m_.faces[f];
    const std::uint32_t p = face_piece[f];
    piece_of_[t.x] = piece_of_[t.y] = piece_of_[t.z] = p;
    ++piece_faces_[p];
    piece_area[p] += face_area[f];
    for (int k = 0; k < 3; ++k) piece_box_[p].extend(m_.positions[t[k]]);
  }
  // Vertices of each piece, grouped.
  Groups by_piece = group_by(nv, n, [&](std::size_t v) { return piece_of_[v]; });
  piece_start_ = std::move(by_piece.start);
  piece_vertices_ = std::move(by_piece.items);
  // A piece's outline is seen along its length and its surface over its
  // area: the contour each view sees per unit of area (what the silhouette
  // metrics count against what a quadric charges) grows as 1 / thickness.
  // Thickness = area / (pi x the bounds' diagonal): 2r for a tube, the
  // radius for a sphere, 1.1 sides for a cube, noise or curvature aside.
  piece_weight_.assign(n, 1.0);
  thin_pieces_ = 0;
  if (opt_.thin_piece_size > 0)
    for (std::uint32_t p = 0; p < n; ++p) {
      const double length = piece_box_[p].diagonal();
      if (!(length > 0 && piece_area[p] > 0)) continue;
      const double thickness = piece_area[p] / (glm::pi<double>() * length);
      if (thickness >= opt_.thin_piece_size) continue;
      piece_weight_[p] = opt_.thin_piece_size / thickness;
      ++thin_pieces_;
    }
  return face_piece;
}

void Decimator::price_pieces(const std::vector<std::uint32_t>& face_piece, const std::vector<double>& face_area,
                             const std::vector<Weight>& face_weight) {
  const std::size_t n = piece_faces_.size(), nf = face_piece.size();
  // Sums of the faces' squared tangents (the radius x sqrt(1 / D^2)) and
  // areas, both weighted by the importance; the angle is the arc tangent
  // of their RMS, as a collapse's (angle_cost).
  piece_cost_.assign(n, 0.0);
  std::vector<double> piece_weighted_area(n, 0.0), radius(n);
  for (std::size_t p = 0; p < n; ++p) radius[p] = 0.5 * piece_box_[p].diagonal();
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t p = face_piece[f];
    const double a = face_area[f] * face_weight[f].importance;
    piece_cost_[p] += a * radius[p] * radius[p] * face_weight[f].inv_d2;
    piece_weighted_area[p] += a;
  }
  piece_error_deg_.resize(n);
  for (std::uint32_t p = 0; p < n; ++p) {
    const double cost = angle_cost(piece_cost_[p], piece_weighted_area[p]);
    piece_error_deg_[p] = rms_deg(cost, piece_weighted_area[p]);
    piece_cost_[p] = piece_weight_[p] * cost;
  }
}

void Decimator::build_adjacency() {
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

}  // namespace meshprep::decimation
