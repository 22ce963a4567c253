// Culling's group tests (cull_internal.h): whole pieces by their bounds,
// then cells of faces too small, as seen, to tell apart.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

#include "meshprep/decimate.h"
#include "meshprep/stats.h"
#include "projector/raytrace/cull_internal.h"

namespace projector::cull_detail {

namespace {

/// Where a ray from `o` along unit `d` enters `b` (0 when `o` is inside);
/// negative when it misses.
double entry_distance(const meshprep::Box3& b, const glm::dvec3& o, const glm::dvec3& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < b.min[k] || o[k] > b.max[k]) return -1;
      continue;
    }
    double a = (b.min[k] - o[k]) / d[k], c = (b.max[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a), t1 = std::min(t1, c);
  }
  return t0 <= t1 ? t0 : -1;
}

meshprep::Box3 face_box(const meshprep::Mesh& m, std::size_t f) {
  meshprep::Box3 b;
  for (int k = 0; k < 3; ++k) b.extend(m.positions[m.faces[f][k]]);
  return b;
}

void merge(meshprep::Box3& into, const meshprep::Box3& b) {
  into.min = glm::min(into.min, b.min);
  into.max = glm::max(into.max, b.max);
}

/// A group's faces' state: seen when its bounds are reached from its eyes,
/// else hidden.
bool group_reached(const CullContext& ctx, const meshprep::Box3& box, std::size_t& rays) {
  std::vector<std::pair<double, int>> order;
  std::vector<glm::dvec3> eyes;
  ctx.nearest_eyes(box, order, eyes);
  return box_reached(ctx.scene, box, eyes, rays);
}

/// Whether `b` subtends less than the cell angle from the nearest place.
bool subtends_a_cell(const CullContext& ctx, const meshprep::Box3& b) {
  const double d =
      std::max(ctx.viewing.distance(b.center()) - 0.5 * b.diagonal(), meshprep::kMinViewDistancePerExtent * ctx.extent);
  return b.diagonal() < d * std::tan(glm::radians(ctx.opt.cell_angle_deg));
}

/// Pieces: one too small to tell apart as seen is a cell (seen whole when
/// the images hit a face of it or its bounds are reached, else hidden); a
/// larger one none of whose faces the images hit is hidden whole when its
/// bounds are.
void decide_pieces(const CullContext& ctx, std::vector<std::atomic<char>>& state, CullReport& rep) {
  const meshprep::Mesh& m = ctx.mesh;
  std::size_t n_pieces = 0;
  const std::vector<std::uint32_t> piece = meshprep::face_pieces(m.faces, m.vertex_count(), {}, &n_pieces);
  std::vector<meshprep::Box3> box(n_pieces);
  std::vector<char> any_seen(n_pieces, 0);
  std::vector<std::uint32_t> faces(n_pieces, 0);
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    merge(box[piece[f]], face_box(m, f));
    any_seen[piece[f]] |= state[f].load(std::memory_order_relaxed) == kSeen;
    ++faces[piece[f]];
  }
  // Per piece: kUndecided (its faces go on), kSeen or kHidden (all of them).
  std::vector<char> to(n_pieces, kUndecided), small(n_pieces, 0);
  std::atomic<std::size_t> rays{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_pieces, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::size_t n = 0;
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      small[p] = faces[p] >= 2 && subtends_a_cell(ctx, box[p]);
      if (small[p] && any_seen[p])
        to[p] = kSeen;
      else if (small[p] || !any_seen[p])
        to[p] = group_reached(ctx, box[p], n) ? (small[p] ? kSeen : kUndecided) : kHidden;
    }
    rays += n;
  });
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    const char t = to[piece[f]];
    if (t == kUndecided || state[f].load(std::memory_order_relaxed) != kUndecided) continue;
    state[f].store(t, std::memory_order_relaxed);
    if (small[piece[f]]) ++(t == kSeen ? rep.cell_faces_seen : rep.cell_faces_hidden);
  }
  for (std::uint32_t p = 0; p < n_pieces; ++p) {
    rep.cells += small[p];
    if (to[p] == kHidden) ++rep.pieces_hidden, rep.faces_in_hidden_pieces += faces[p];
  }
  rep.group_rays += rays.load();
}

/// A cell of the grid whose spacing at distance D from the viewing region
/// is about D tan(cell_angle) / 2 (the nearest power of two of a unit that follows
/// the extent), so that its faces' bounds subtend less than the angle:
/// (level, x, y, z) in 6 + 3 x 19 bits. kNoCell: a face larger than its
/// cell, tested alone.
constexpr std::uint64_t kNoCell = ~std::uint64_t(0);

std::uint64_t cell_of(const CullContext& ctx, const meshprep::Box3& fb, const glm::dvec3& origin, double unit) {
  const glm::dvec3 c = fb.center();
  const double d = std::max(ctx.viewing.distance(c), meshprep::kMinViewDistancePerExtent * ctx.extent);
  const double spacing = d * std::tan(glm::radians(ctx.opt.cell_angle_deg)) / 2;
  if (!(spacing > unit)) return kNoCell;
  const int level = std::min(63, int(std::lround(std::log2(spacing / unit))));
  const double cell = std::ldexp(unit, level);
  if (fb.diagonal() > cell) return kNoCell;
  std::uint64_t key = std::uint64_t(level) << 57;
  for (int k = 0; k < 3; ++k) {
    const double i = std::floor((c[k] - origin[k]) / cell) + double(1 << 18);
    if (!(i >= 0 && i < double(1 << 19))) return kNoCell;
    key |= std::uint64_t(i) << (19 * k);
  }
  return key;
}

/// Cells of small faces: kept together when a face of theirs was hit,
/// else (with at least min_cell_faces) tested by their bounds.
void decide_cells(const CullContext& ctx, std::vector<std::atomic<char>>& state, CullReport& rep) {
  const meshprep::Mesh& m = ctx.mesh;
  const glm::dvec3 origin = m.bounds().center();
  const double unit = std::ldexp(std::max(ctx.extent, ctx.scene.extent()), -30);
  if (!(unit > 0)) return;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(m.face_count());
  tbb::parallel_for(std::size_t(0), m.face_count(), [&](std::size_t f) {
    const bool open = state[f].load(std::memory_order_relaxed) != kHidden;
    keyed[f] = {open ? cell_of(ctx, face_box(m, f), origin, unit) : kNoCell, std::uint32_t(f)};
  });
  keyed.erase(std::remove_if(keyed.begin(), keyed.end(), [](const auto& k) { return k.first == kNoCell; }),
              keyed.end());
  tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end) of each cell of two faces or more
  for (std::size_t i = 0, j; i < keyed.size(); i = j) {
    for (j = i + 1; j < keyed.size() && keyed[j].first == keyed[i].first;) ++j;
    if (j - i >= 2) runs.emplace_back(i, j);
  }
  std::atomic<std::size_t> rays{0}, seen_faces{0}, hidden_faces{0}, cells{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::size_t n_rays = 0, n_seen = 0, n_hidden = 0, n_cells = 0;
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const auto [b, e] = runs[c];
      std::size_t open = 0;
      bool hit = false;
      meshprep::Box3 box;
      for (std::size_t i = b; i < e; ++i) {
        const char s = state[keyed[i].second].load(std::memory_order_relaxed);
        hit |= s == kSeen;
        open += s == kUndecided;
        merge(box, face_box(m, keyed[i].second));
      }
      if (open == 0 || (!hit && open < std::size_t(std::max(ctx.opt.min_cell_faces, 2)))) continue;
      ++n_cells;
      const char to = hit || group_reached(ctx, box, n_rays) ? kSeen : kHidden;
      for (std::size_t i = b; i < e; ++i) {
        std::atomic<char>& s = state[keyed[i].second];
        if (s.load(std::memory_order_relaxed) == kUndecided) s.store(to, std::memory_order_relaxed);
      }
      (to == kSeen ? n_seen : n_hidden) += open;
    }
    rays += n_rays, seen_faces += n_seen, hidden_faces += n_hidden, cells += n_cells;
  });
  rep.cells += cells.load();
  rep.cell_faces_seen += seen_faces.load();
  rep.cell_faces_hidden += hidden_faces.load();
  rep.group_rays += rays.load();
}

}  // namespace

bool box_reached(const RayScene& scene, const meshprep::Box3& box, const std::vector<glm::dvec3>& eyes,
                 std::size_t& rays) {
  const glm::dvec3 hair = glm::dvec3(1e-4 * box.diagonal() + 1e-6 * scene.extent());
  const meshprep::Box3 grown{box.min - hair, box.max + hair};
  const glm::dvec3 c = box.center(), h = 0.5 * box.size();
  std::vector<glm::dvec3> points = {c};
  for (int i = 0; i < 8; ++i) points.push_back(c + h * glm::dvec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  for (int k = 0; k < 3; ++k)
    for (const double s : {-1.0, 1.0}) {
      glm::dvec3 p = c;
      p[k] += s * h[k];
      points.push_back(p);
    }
  for (const glm::dvec3& e : eyes) {
    if (entry_distance(grown, e, glm::dvec3(1, 0, 0)) == 0) return true;  // inside
    for (const glm::dvec3& p : points) {
      const glm::dvec3 d = p - e;
      const double dist = glm::length(d);
      if (!(dist > 0)) return true;
      const glm::dvec3 u = d / dist;
      const double t = entry_distance(grown, e, u);
      if (t < 0) continue;
      ++rays;
      if (!scene.occluded(e, u, 0.0f, static_cast<float>(t * (1.0 - 2e-5)))) return true;
    }
  }
  return false;
}

void decide_groups(const CullContext& ctx, std::vector<std::atomic<char>>& state, CullReport& rep) {
  decide_pieces(ctx, state, rep);
  decide_cells(ctx, state, rep);
}

}  // namespace projector::cull_detail
