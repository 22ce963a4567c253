#include "meshprep/retopo/shells.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <unordered_map>

#include "meshprep/algo/disjoint_sets.h"
#include "meshprep/retopo/cgal_shells.h"
#include "meshprep/solids.h"
#include "meshprep/stats.h"
#include "meshprep/util/timer.h"

namespace meshprep {

std::optional<ShellOptions> shell_options_for(const std::string& mode) {
  if (mode == "off") return std::nullopt;
  if (mode != "union" && mode != "wrap" && mode != "both")
    throw std::invalid_argument("shells must be 'off', 'union', 'wrap' or 'both', not '" + mode + "'");
  ShellOptions o;
  o.unions = mode != "wrap";
  o.wraps = mode != "union";
  return o;
}

std::ostream& operator<<(std::ostream& os, const ShellOptions& o) {
  os << "ShellOptions[" << (o.unions ? "unions" : "no unions");
  if (o.wraps) {
    os << ", wraps (alpha ";
    if (o.wrap_angle_deg < 0)
      os << "from the budget";
    else
      os << o.wrap_angle_deg << " deg";
    os << ", offset ";
    if (o.offset_angle_deg < 0)
      os << "alpha / " << kWrapOffsetsPerAlpha;
    else
      os << o.offset_angle_deg << " deg";
    os << ", clusters of " << o.min_wrap_faces << " faces or more)";
  }
  return os << "]";
}

std::ostream& operator<<(std::ostream& os, const ShellReport& r) {
  return os << "ShellReport[" << r.input_faces << " -> " << r.output_faces << " faces; " << r.unions << " unions of "
            << r.pieces_united << " pieces (" << r.union_refused << " refused), " << r.wraps << " wraps of "
            << r.pieces_wrapped << " pieces (" << r.wraps_not_smaller << " not smaller, alpha " << r.wrap_angle_deg
            << " deg, offset " << r.offset_angle_deg << " deg); " << r.shells_not_better
            << " not better at the budget; " << r.faces_replaced << " faces replaced by " << r.faces_added << "; "
            << r.seconds << " s]";
}

namespace {

/// Degrees: the wrap's angle at least (and without a face target), and its
/// derived offset's.
constexpr double kMinWrapAngleDeg = 0.5, kMinWrapOffsetDeg = 0.02;

/// Nearest of a set of points, on a uniform grid of about 2 points a cell.
class NearestPoint {
 public:
  explicit NearestPoint(std::vector<glm::dvec3> points) : points_(std::move(points)) {
    Box3 b;
    for (const glm::dvec3& p : points_) b.extend(p);
    origin_ = b.min;
    const glm::dvec3 s = glm::max(b.size(), glm::dvec3(1e-12 * (b.diagonal() + 1e-300)));
    const double per = std::cbrt(s.x * s.y * s.z / std::max<double>(1, 0.5 * double(points_.size())));
    cell_ = std::max(per, 1e-9 * b.diagonal() + 1e-300);
    for (std::uint32_t i = 0; i < points_.size(); ++i) cells_[key(index_of(points_[i]))].push_back(i);
  }
  /// The index of the point nearest `q`.
  std::uint32_t nearest(const glm::dvec3& q) const {
    if (points_.empty()) return 0;
    const glm::ivec3 c = index_of(q);
    std::uint32_t best = 0;
    double best2 = std::numeric_limits<double>::infinity();
    for (int r = 0;; ++r) {
      for (int x = -r; x <= r; ++x)
        for (int y = -r; y <= r; ++y)
          for (int z = -r; z <= r; ++z) {
            if (std::max({std::abs(x), std::abs(y), std::abs(z)}) != r) continue;  // the shell of ring r
            const auto it = cells_.find(key(c + glm::ivec3(x, y, z)));
            if (it == cells_.end()) continue;
            for (const std::uint32_t i : it->second) {
              const glm::dvec3 d = points_[i] - q;
              const double d2 = glm::dot(d, d);
              if (d2 < best2 || (d2 == best2 && i < best)) best2 = d2, best = i;
            }
          }
      // Ring r covers every point within r cells of q's cell.
      if (best2 <= (r * cell_) * (r * cell_) || r > 1 << 20) return best;
    }
  }

 private:
  glm::ivec3 index_of(const glm::dvec3& p) const { return glm::ivec3(glm::floor((p - origin_) / cell_)); }
  static std::uint64_t key(const glm::ivec3& c) {
    return (std::uint64_t(std::uint32_t(c.x) & 0x1fffff) << 42) | (std::uint64_t(std::uint32_t(c.y) & 0x1fffff) << 21) |
           std::uint64_t(std::uint32_t(c.z) & 0x1fffff);
  }
  std::vector<glm::dvec3> points_;
  glm::dvec3 origin_{0.0};
  double cell_ = 1;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

glm::dvec3 centroid(const Mesh& m, std::size_t f) {
  return (m.positions[m.faces[f].x] + m.positions[m.faces[f].y] + m.positions[m.faces[f].z]) / 3.0;
}

/// The mesh's connected pieces: each one's faces and bounds.
struct Pieces {
  std::vector<std::vector<std::uint32_t>> faces;
  std::vector<Box3> bounds;
};

Pieces find_pieces(const Mesh& m) {
  std::size_t n = 0;
  const std::vector<std::uint32_t> piece = face_pieces(m.faces, m.vertex_count(), {}, &n);
  Pieces p;
  p.faces.resize(n);
  p.bounds.resize(n);
  for (std::uint32_t f = 0; f < m.face_count(); ++f) {
    p.faces[piece[f]].push_back(f);
    for (int k = 0; k < 3; ++k) p.bounds[piece[f]].extend(m.positions[m.faces[f][k]]);
  }
  return p;
}

/// Groups of `candidates` whose bounds, each grown by grow[i], overlap
/// (sweep along x), in ascending order, groups of two or more only.
std::vector<std::vector<std::uint32_t>> overlapping(const std::vector<std::uint32_t>& candidates,
                                                    const std::vector<Box3>& bounds, const std::vector<double>& grow) {
  auto lo = [&](std::uint32_t i) { return bounds[candidates[i]].min - glm::dvec3(grow[i]); };
  auto hi = [&](std::uint32_t i) { return bounds[candidates[i]].max + glm::dvec3(grow[i]); };
  std::vector<std::uint32_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return lo(a).x < lo(b).x; });
  DisjointSets sets(candidates.size());
  std::vector<std::uint32_t> active;
  for (const std::uint32_t i : order) {
    active.erase(std::remove_if(active.begin(), active.end(), [&](std::uint32_t j) { return hi(j).x < lo(i).x; }),
                 active.end());
    for (const std::uint32_t j : active)
      if (glm::all(glm::lessThanEqual(lo(i), hi(j))) && glm::all(glm::lessThanEqual(lo(j), hi(i)))) sets.unite(i, j);
    active.push_back(i);
  }
  std::vector<std::vector<std::uint32_t>> groups(candidates.size());
  for (std::uint32_t i = 0; i < candidates.size(); ++i) groups[sets.find(i)].push_back(candidates[i]);
  groups.erase(std::remove_if(groups.begin(), groups.end(), [](const auto& g) { return g.size() < 2; }), groups.end());
  for (auto& g : groups) std::sort(g.begin(), g.end());
  std::sort(groups.begin(), groups.end());
  return groups;
}

/// The faces of `m` listed, as a soup of their own about `origin`.
cgal::Soup soup_of(const Mesh& m, const std::vector<std::uint32_t>& faces, const glm::dvec3& origin) {
  cgal::Soup s;
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  for (const std::uint32_t f : faces) {
    glm::uvec3 t;
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = index.emplace(m.faces[f][k], std::uint32_t(s.positions.size()));
      if (fresh) s.positions.push_back(m.positions[m.faces[f][k]] - origin);
      t[k] = it->second;
    }
    s.faces.push_back(t);
  }
  return s;
}

/// Union shells of the closed pieces whose bounds touch or overlap.
std::vector<Shell> union_shells(const Mesh& m, const Pieces& pieces, const std::vector<char>& taken, double hair,
                                ShellReport& rep) {
  const Solids solids = find_solids(m);
  std::vector<std::uint32_t> closed;
  for (std::uint32_t p = 0; p < pieces.faces.size(); ++p) {
    if (taken[p]) continue;
    const std::uint32_t s = solids.face_solid[pieces.faces[p][0]];
    const bool one_solid =
        s != Solids::kNotSolid && std::all_of(pieces.faces[p].begin(), pieces.faces[p].end(),
                                              [&](std::uint32_t f) { return solids.face_solid[f] == s; });
    if (one_solid) closed.push_back(p);
  }
  std::vector<Shell> shells;
  for (const auto& group : overlapping(closed, pieces.bounds, std::vector<double>(closed.size(), hair))) {
    Box3 b;
    for (const std::uint32_t p : group) b.extend(pieces.bounds[p].min), b.extend(pieces.bounds[p].max);
    Shell sh;
    sh.origin = b.center();
    cgal::Soup acc = soup_of(m, pieces.faces[group[0]], sh.origin);
    std::vector<std::uint32_t> united = {group[0]};
    // Each piece joins the union when CGAL unites it and the result stays
    // one piece (bounds that overlap without the surfaces meeting add
    // nothing).
    for (std::size_t i = 1; i < group.size(); ++i) {
      cgal::Soup out;
      if (cgal::unite(acc, soup_of(m, pieces.faces[group[i]], sh.origin), out)) {
        std::size_t n = 0;
        face_pieces(out.faces, out.positions.size(), {}, &n);
        if (n == 1) {
          acc = std::move(out);
          united.push_back(group[i]);
          continue;
        }
      }
      ++rep.union_refused;
    }
    if (united.size() < 2) continue;
    for (const std::uint32_t p : united)
      sh.replaced.insert(sh.replaced.end(), pieces.faces[p].begin(), pieces.faces[p].end());
    sh.surface = std::move(acc);
    ++rep.unions, rep.pieces_united += united.size();
    shells.push_back(std::move(sh));
  }
  return shells;
}

/// Wrap shells of clusters of small pieces.
std::vector<Shell> wrap_shells(const Mesh& m, const Pieces& pieces, const std::vector<char>& taken,
                               const ViewingRegion& viewing, double min_distance, double angle_deg, double offset_deg,
                               const ShellOptions& opt, ShellReport& rep) {
  const double t_alpha = std::tan(glm::radians(angle_deg));
  auto distance = [&](const Box3& b) {
    return std::max(viewing.distance(b.center()) - 0.5 * b.diagonal(), min_distance);
  };
  // Pieces small beside the alpha their distance gives (clutter, not a
  // statue or the ground under everything): at most 16 alphas across.
  std::vector<std::uint32_t> small;
  std::vector<double> grow;
  for (std::uint32_t p = 0; p < pieces.faces.size(); ++p) {
    if (taken[p]) continue;
    const double alpha = distance(pieces.bounds[p]) * t_alpha;
    if (pieces.bounds[p].diagonal() > 16 * alpha) continue;
    small.push_back(p);
    grow.push_back(0.5 * alpha);
  }
  std::vector<Shell> shells;
  // The clusters to wrap, then their wraps (in parallel: each its own CGAL
  // call), kept in the clusters' order.
  struct Cluster {
    std::size_t pieces = 0;
    std::vector<std::uint32_t> faces;
    Box3 bounds;
    double distance = 0;  ///< from the viewing region (never below min_distance)
  };
  std::vector<Cluster> clusters;
  for (const auto& group : overlapping(small, pieces.bounds, grow)) {
    Cluster c;
    c.pieces = group.size();
    for (const std::uint32_t p : group) {
      c.bounds.extend(pieces.bounds[p].min), c.bounds.extend(pieces.bounds[p].max);
      c.faces.insert(c.faces.end(), pieces.faces[p].begin(), pieces.faces[p].end());
    }
    if (c.faces.size() < opt.min_wrap_faces) continue;
    c.distance = distance(c.bounds);
    if (c.bounds.diagonal() > 64 * c.distance * t_alpha) continue;  // too large to wrap at its alpha
    clusters.push_back(std::move(c));
  }
  std::vector<Shell> made(clusters.size());
  tbb::parallel_for(std::size_t(0), clusters.size(), [&](std::size_t i) {
    const double d = clusters[i].distance;
    made[i].origin = clusters[i].bounds.center();
    made[i].surface = cgal::alpha_wrap(soup_of(m, clusters[i].faces, made[i].origin), d * t_alpha,
                                       d * std::tan(glm::radians(offset_deg)));
  });
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    Shell& sh = made[i];
    if (sh.surface.faces.empty() || sh.surface.faces.size() >= clusters[i].faces.size()) {
      ++rep.wraps_not_smaller;
      continue;
    }
    sh.replaced = std::move(clusters[i].faces);
    sh.wrap = true;
    ++rep.wraps, rep.pieces_wrapped += clusters[i].pieces;
    shells.push_back(std::move(sh));
  }
  return shells;
}

/// The mesh with the shells' replaced faces gone and their surfaces added
/// (new sources from first_new_source), and what each new source stands for.
void replace(Mesh& m, const std::vector<const Shell*>& shells, ShellResult& res) {
  std::vector<char> gone(m.face_count(), 0);
  for (const Shell* sh : shells)
    for (const std::uint32_t f : sh->replaced) gone[f] = 1;
  Mesh out;
  out.positions = m.positions;
  out.normals = m.normals, out.uv0 = m.uv0, out.colors = m.colors, out.materials = m.materials;
  for (std::uint32_t f = 0; f < m.face_count(); ++f) {
    if (gone[f]) continue;
    out.faces.push_back(m.faces[f]);
    out.face_source.push_back(m.face_source[f]);
    if (m.has_face_materials()) out.face_material.push_back(m.face_material[f]);
  }
  std::uint32_t next = res.first_new_source;
  for (const Shell* shell : shells) {
    const Shell& sh = *shell;
    const auto v0 = std::uint32_t(out.positions.size());
    for (const glm::dvec3& p : sh.surface.positions) out.positions.push_back(p + sh.origin);
    std::vector<glm::dvec3> normal(sh.surface.positions.size(), glm::dvec3(0.0));
    std::vector<glm::dvec3> centres;
    for (const glm::uvec3& t : sh.surface.faces) {
      const glm::dvec3 a = sh.surface.positions[t.x], b = sh.surface.positions[t.y], c = sh.surface.positions[t.z];
      const glm::dvec3 n = glm::cross(b - a, c - a);
      for (int k = 0; k < 3; ++k) normal[t[k]] += n;
      centres.push_back((a + b + c) / 3.0 + sh.origin);
      out.faces.push_back(t + glm::uvec3(v0));
      out.face_source.push_back(next++);
      if (m.has_face_materials()) out.face_material.push_back(m.face_material[sh.replaced[0]]);
    }
    if (m.has_normals())
      for (const glm::dvec3& n : normal) out.normals.push_back(glm::vec3(glm::length(n) > 0 ? glm::normalize(n) : n));
    if (m.has_uv0()) out.uv0.resize(out.positions.size(), glm::vec2(0.0f));
    if (m.has_colors()) out.colors.resize(out.positions.size(), glm::vec4(1.0f));
    // Each replaced face is listed by the new face nearest its centroid.
    const NearestPoint nearest(centres);
    std::vector<std::vector<std::uint32_t>> lists(centres.size());
    for (const std::uint32_t f : sh.replaced) {
      const glm::dvec3 c = centroid(m, f);
      lists[nearest.nearest(c)].push_back(m.face_source[f]);
      res.replaced_centroids.push_back(c);
      res.replaced_sources.push_back(m.face_source[f]);
    }
    for (auto& l : lists) {
      std::sort(l.begin(), l.end());
      res.sources.insert(res.sources.end(), l.begin(), l.end());
      res.start.push_back(std::uint32_t(res.sources.size()));
    }
    res.report.faces_replaced += sh.replaced.size();
    res.report.faces_added += sh.surface.faces.size();
  }
  m = std::move(out);
}

}  // namespace

double budget_angle_deg(std::size_t faces) {
  const double deg_per_rad = glm::degrees(1.0), sphere_deg2 = 4 * glm::radians(180.0) * deg_per_rad * deg_per_rad;
  return std::sqrt(sphere_deg2 / double(std::max<std::size_t>(faces, 1)));
}

ShellCandidates find_shells(const Mesh& mesh, const ViewingRegion& viewing, const ShellOptions& opt,
                            std::size_t target_faces) {
  const Timer t0;
  ShellCandidates c;
  ShellReport& rep = c.report;
  rep.input_faces = rep.output_faces = mesh.face_count();
  rep.wrap_angle_deg = opt.wrap_angle_deg >= 0 ? opt.wrap_angle_deg
                       : target_faces > 0      ? std::max(kMinWrapAngleDeg, budget_angle_deg(target_faces))
                                               : kMinWrapAngleDeg;
  rep.offset_angle_deg = opt.offset_angle_deg >= 0
                             ? opt.offset_angle_deg
                             : std::max(kMinWrapOffsetDeg, rep.wrap_angle_deg / kWrapOffsetsPerAlpha);
  const ViewingRegion region = viewing.empty() ? ViewingRegion::around(mesh.bounds()) : viewing;
  const double extent = region.extent() > 0 ? region.extent() : mesh.bounds().diagonal();
  const Pieces pieces = find_pieces(mesh);
  // Wraps first: a cluster's closed pieces are in its wrap, not in unions
  // of their own; unions join the closed pieces left.
  std::vector<char> taken(pieces.faces.size(), 0);
  if (opt.wraps) {
    c.shells = wrap_shells(mesh, pieces, taken, region, kMinViewDistancePerExtent * extent, rep.wrap_angle_deg,
                           rep.offset_angle_deg, opt, rep);
    std::vector<std::uint32_t> piece_of(mesh.face_count());
    for (std::uint32_t p = 0; p < pieces.faces.size(); ++p)
      for (const std::uint32_t f : pieces.faces[p]) piece_of[f] = p;
    for (const Shell& sh : c.shells)
      for (const std::uint32_t f : sh.replaced) taken[piece_of[f]] = 1;
  }
  if (opt.unions)
    for (Shell& u : union_shells(mesh, pieces, taken, 1e-6 * extent, rep)) c.shells.push_back(std::move(u));
  for (Shell& sh : c.shells) std::sort(sh.replaced.begin(), sh.replaced.end());
  rep.seconds = t0.seconds();
  return c;
}

ShellResult apply_shells(Mesh& mesh, const ShellCandidates& candidates, const std::vector<char>& keep) {
  const Timer t0;
  ShellResult res;
  res.report = candidates.report;
  for (const std::uint32_t s : mesh.face_source) res.first_new_source = std::max(res.first_new_source, s + 1);
  std::vector<const Shell*> kept;
  for (std::size_t i = 0; i < candidates.shells.size(); ++i)
    if (keep.empty() || keep.at(i))
      kept.push_back(&candidates.shells[i]);
    else
      ++res.report.shells_not_better;
  if (!kept.empty()) replace(mesh, kept, res);
  res.report.output_faces = mesh.face_count();
  res.report.seconds += t0.seconds();
  return res;
}

ShellResult make_shells(Mesh& mesh, const ViewingRegion& viewing, const ShellOptions& opt, std::size_t target_faces) {
  return apply_shells(mesh, find_shells(mesh, viewing, opt, target_faces));
}

void compose_provenance(const ShellResult& shells, const Mesh& output, DecimateResult& r) {
  if (shells.new_sources() == 0 || r.sources_start.empty()) return;
  const NearestPoint nearest(shells.replaced_centroids);
  std::vector<std::uint32_t> start = {0}, sources;
  for (std::size_t i = 0; i + 1 < r.sources_start.size(); ++i) {
    const std::size_t begin = sources.size();
    for (std::uint32_t k = r.sources_start[i]; k < r.sources_start[i + 1]; ++k) {
      const std::uint32_t s = r.sources[k];
      if (s < shells.first_new_source) {
        sources.push_back(s);
        continue;
      }
      const std::uint32_t n = s - shells.first_new_source;
      sources.insert(sources.end(), shells.sources.begin() + shells.start[n],
                     shells.sources.begin() + shells.start[n + 1]);
    }
    if (sources.size() == begin && i < output.face_count())
      sources.push_back(shells.replaced_sources[nearest.nearest(centroid(output, i))]);
    std::sort(sources.begin() + std::ptrdiff_t(begin), sources.end());
    start.push_back(std::uint32_t(sources.size()));
  }
  r.sources_start = std::move(start);
  r.sources = std::move(sources);
}

}  // namespace meshprep
