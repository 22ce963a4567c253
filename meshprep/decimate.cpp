#include "meshprep/decimate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>

#include "meshprep/util/check.h"

namespace meshprep {

double ViewingRegion::distance(const glm::dvec3& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : points) best = std::min(best, glm::length(p - q));
  for (const auto& [lo, hi] : boxes) best = std::min(best, glm::length(p - glm::clamp(p, lo, hi)));
  return best;
}

ViewingRegion ViewingRegion::around(const Box3& b) {
  ViewingRegion r;
  if (b.empty()) return r;
  const glm::dvec3 c = b.center(), h = glm::max(b.size(), glm::dvec3(1e-6));  // grown to twice the size
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) r.points.push_back(c + glm::dvec3(x, y, z) * h);
  return r;
}

namespace {

constexpr double kRadToDeg = 57.29577951308232;

/// Symmetric 4x4 quadric (10 coefficients) plus the area it covers.
struct Quadric {
  double a2 = 0, ab = 0, ac = 0, ad = 0, b2 = 0, bc = 0, bd = 0, c2 = 0, cd = 0, d2 = 0, area = 0;
  static Quadric plane(const glm::dvec3& n, double d, double w) {
    Quadric q;
    q.a2 = w * n.x * n.x, q.ab = w * n.x * n.y, q.ac = w * n.x * n.z, q.ad = w * n.x * d;
    q.b2 = w * n.y * n.y, q.bc = w * n.y * n.z, q.bd = w * n.y * d;
    q.c2 = w * n.z * n.z, q.cd = w * n.z * d, q.d2 = w * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a2 += o.a2, ab += o.ab, ac += o.ac, ad += o.ad, b2 += o.b2, bc += o.bc, bd += o.bd, c2 += o.c2, cd += o.cd,
        d2 += o.d2, area += o.area;
    return *this;
  }
  double eval(const glm::dvec3& p) const {
    const double x = p.x, y = p.y, z = p.z;
    return a2 * x * x + 2 * ab * x * y + 2 * ac * x * z + 2 * ad * x + b2 * y * y + 2 * bc * y * z + 2 * bd * y +
           c2 * z * z + 2 * cd * z + d2;
  }
  /// The minimiser, when the system is well conditioned.
  bool optimum(glm::dvec3& out) const {
    const glm::dmat3 A(a2, ab, ac, ab, b2, bc, ac, bc, c2);
    const double det = glm::determinant(A);
    const double scale = std::abs(a2 * b2 * c2) + 1e-300;
    if (std::abs(det) < 1e-9 * scale) return false;
    out = -(glm::inverse(A) * glm::dvec3(ad, bd, cd));
    return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
  }
};

constexpr std::uint32_t kRemovePiece = 0xffffffffu;

struct Candidate {
  double cost;         ///< for ordering (error plus a tie-break)
  double error;        ///< the quadric error alone (a piece: its area x its angular size^2)
  std::uint32_t u, v;  ///< collapse u into v; u == kRemovePiece: remove piece v
  std::uint32_t ver_u, ver_v;
  glm::dvec3 target;
  bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
};

class Decimator {
 public:
  Decimator(Mesh& m, const DecimateOptions& opt) : m_(m), opt_(opt) {
    const std::size_t nv = m.vertex_count(), nf = m.face_count();
    vf_.resize(nv);
    for (std::uint32_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) vf_[m.faces[f][k]].push_back(f);
    face_alive_.assign(nf, 1);
    vert_alive_.assign(nv, 1);
    version_.assign(nv, 0);
    alive_faces_ = nf;
    viewing_ = opt.viewing.empty() ? ViewingRegion::around(m.bounds()) : opt.viewing;
    cos_flip_ = std::cos(opt.max_normal_turn_deg / kRadToDeg);
    const double diag = std::max(m.bounds().diagonal(), 1e-9);
    tie_scale_ = 1e-14 / (diag * diag);
    build_quadrics();
  }

  DecimateResult run() {
    DecimateResult r;
    r.input_faces = alive_faces_;
    for (std::uint32_t v = 0; v < m_.vertex_count(); ++v)
      for (std::uint32_t f : vf_[v])
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t w = m_.faces[f][k];
          if (w > v) push(v, w);  // each edge once from its lower end (both directions are tried inside)
        }
    if (opt_.remove_pieces) push_pieces();
    r.stop_reason = "no valid collapse left";
    bool kept_last_piece = false;
    while (!heap_.empty()) {
      if (opt_.target_faces > 0 && alive_faces_ <= opt_.target_faces) {
        r.stop_reason = "target faces reached";
        break;
      }
      const Candidate c = heap_.top();
      heap_.pop();
      if (c.u == kRemovePiece) {
        if (piece_faces_[c.v] == 0) continue;
        // Never the last piece: an empty mesh is no answer to any budget, so
        // the result stays above the target instead, and says why.
        if (piece_faces_[c.v] >= alive_faces_) {
          kept_last_piece = true;
          continue;
        }
        const double err = piece_area_[c.v] > 0 ? std::sqrt(c.error / piece_area_[c.v]) * kRadToDeg : 0.0;
        if (opt_.max_error_deg > 0 && err > opt_.max_error_deg) {
          r.stop_reason = "error limit reached";
          break;
        }
        remove_piece(c.v);
        r.max_error_deg = std::max(r.max_error_deg, err);
        ++r.pieces_removed;
        continue;
      }
      if (!vert_alive_[c.u] || !vert_alive_[c.v] || version_[c.u] != c.ver_u || version_[c.v] != c.ver_v) continue;
      const double err = error_deg(c.error, c.u, c.v);
      if (opt_.max_error_deg > 0 && err > opt_.max_error_deg) {
        r.stop_reason = "error limit reached";
        break;
      }
      if (!valid(c.u, c.v, c.target)) continue;
      collapse(c.u, c.v, c.target);
      r.max_error_deg = std::max(r.max_error_deg, err);
      ++r.collapses;
    }
    if (opt_.target_faces > 0 && alive_faces_ <= opt_.target_faces)
      r.stop_reason = "target faces reached";
    else if (kept_last_piece && r.stop_reason == "no valid collapse left")
      r.stop_reason = "no valid collapse left, and removing the last piece would leave nothing";
    compact();
    r.output_faces = m_.face_count();
    return r;
  }

 private:
  void build_quadrics() {
    q_.assign(m_.vertex_count(), Quadric{});
    const std::size_t nf = m_.face_count();
    // Edges with one face are open borders: they get perpendicular planes.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;
    edges.reserve(3 * nf);
    for (std::uint32_t f = 0; f < nf; ++f) {
      const glm::uvec3 t = m_.faces[f];
      const glm::dvec3 a = m_.positions[t.x], b = m_.positions[t.y], c = m_.positions[t.z];
      glm::dvec3 n = glm::cross(b - a, c - a);
      const double len = glm::length(n);
      if (!(len > 0)) continue;
      n /= len;
      const double area = 0.5 * len;
      const double D = std::max(viewing_.distance((a + b + c) / 3.0), opt_.min_view_distance);
      Quadric q = Quadric::plane(n, -glm::dot(n, a), area / (D * D));
      q.area = area;
      for (int k = 0; k < 3; ++k) q_[t[k]] += q;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t x = t[k], y = t[(k + 1) % 3];
        edges.emplace_back((std::uint64_t(std::min(x, y)) << 32) | std::max(x, y), f);
      }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j].first == edges[i].first) ++j;
      if (j - i == 1) {
        const std::uint32_t x = std::uint32_t(edges[i].first >> 32), y = std::uint32_t(edges[i].first & 0xffffffffu);
        const glm::uvec3 t = m_.faces[edges[i].second];
        const glm::dvec3 a = m_.positions[x], b = m_.positions[y];
        const glm::dvec3 fn = glm::cross(m_.positions[t.y] - m_.positions[t.x], m_.positions[t.z] - m_.positions[t.x]);
        glm::dvec3 n = glm::cross(b - a, fn);
        const double len = glm::length(n), el = glm::length(b - a);
        if (len > 0 && el > 0) {
          n /= len;
          const double D = std::max(viewing_.distance(0.5 * (a + b)), opt_.min_view_distance);
          Quadric q = Quadric::plane(n, -glm::dot(n, a), opt_.border_weight * el * el / (D * D));
          q_[x] += q;
          q_[y] += q;
        }
      }
      i = j;
    }
  }

  /// Connected pieces (by shared vertices), each a candidate for removal at
  /// the cost of its whole area moving by the angle it subtends from the
  /// nearest viewing place: pieces too small to be seen at the error reached
  /// vanish before larger ones are distorted (real scenes are thousands of
  /// pieces that no topology-keeping collapse takes below a few faces).
  void push_pieces() {
    const std::size_t nv = m_.vertex_count();
    std::vector<std::uint32_t> parent(nv);
    for (std::uint32_t i = 0; i < nv; ++i) parent[i] = i;
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const auto& f : m_.faces) {
      const std::uint32_t a = find(f.x), b = find(f.y), c = find(f.z);
      parent[b] = a;
      parent[find(c)] = find(a);
    }
    piece_of_.assign(nv, 0);
    std::vector<std::uint32_t> id(nv, 0xffffffffu);
    std::uint32_t n = 0;
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (vf_[v].empty()) continue;
      const std::uint32_t r = find(v);
      if (id[r] == 0xffffffffu) id[r] = n++;
      piece_of_[v] = id[r];
    }
    piece_faces_.assign(n, 0);
    piece_area_.assign(n, 0.0);
    piece_vertices_.assign(n, {});
    for (std::uint32_t v = 0; v < nv; ++v)
      if (!vf_[v].empty()) piece_vertices_[piece_of_[v]].push_back(v);
    std::vector<Box3> box(n);
    for (std::size_t f = 0; f < m_.face_count(); ++f) {
      const glm::uvec3 t = m_.faces[f];
      const std::uint32_t p = piece_of_[t.x];
      ++piece_faces_[p];
      piece_area_[p] +=
          0.5 * glm::length(glm::cross(m_.positions[t.y] - m_.positions[t.x], m_.positions[t.z] - m_.positions[t.x]));
      for (int k = 0; k < 3; ++k) box[p].extend(m_.positions[t[k]]);
    }
    for (std::uint32_t p = 0; p < n; ++p) {
      const double radius = 0.5 * box[p].diagonal();
      const double D = std::max(viewing_.distance(box[p].center()) - radius, opt_.min_view_distance);
      const double angle = std::atan(radius / D);
      const double err = piece_area_[p] * angle * angle;
      heap_.push({err, err, kRemovePiece, p, 0, 0, glm::dvec3(0.0)});
    }
  }

  void remove_piece(std::uint32_t p) {
    for (std::uint32_t v : piece_vertices_[p]) {
      if (!vert_alive_[v]) continue;
      for (std::uint32_t f : vf_[v])
        if (face_alive_[f]) {
          face_alive_[f] = 0;
          --alive_faces_;
        }
      vf_[v].clear();
      vert_alive_[v] = 0;
    }
    piece_faces_[p] = 0;
  }

  double error_deg(double cost, std::uint32_t u, std::uint32_t v) const {
    const double area = q_[u].area + q_[v].area;
    return area > 0 ? std::sqrt(std::max(cost, 0.0) / area) * kRadToDeg : 0.0;
  }

  void push(std::uint32_t a, std::uint32_t b) {
    Quadric q = q_[a];
    q += q_[b];
    glm::dvec3 best_p;
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t from = a, to = b;
    // Optimal placement first, then either end (the ends keep the collapse
    // a half-edge one when the optimum is ill-conditioned or invalid).
    // The ends first (a half-edge collapse keeps positions exact where the
    // optimum is no better: corners stay corners), then the midpoint and the
    // quadric's optimum when they are clearly better.
    // Differences below `noise` (1e-6 rad RMS over the area) are rounding:
    // they must not move a vertex off an exact position.
    const double noise = 1e-12 * q.area;
    const glm::dvec3 candidates[3] = {m_.positions[b], m_.positions[a], 0.5 * (m_.positions[a] + m_.positions[b])};
    for (int i = 0; i < 3; ++i) {
      const double e = q.eval(candidates[i]);
      if (e < best * (1.0 - 1e-9) - noise) {
        best = e, best_p = candidates[i];
        if (i == 1)
          from = b, to = a;  // keep the vertex the target sits on
        else
          from = a, to = b;
      }
    }
    glm::dvec3 opt_p;
    if (q.optimum(opt_p)) {
      const double e = q.eval(opt_p);
      if (e < best * (1.0 - 1e-9) - noise) best = e, best_p = opt_p, from = a, to = b;
    }
    // Flat regions cost nothing: prefer short edges there, so that they
    // coarsen evenly instead of growing fans around a few vertices.
    const glm::dvec3 e = m_.positions[a] - m_.positions[b];
    heap_.push({std::max(best, 0.0) + tie_scale_ * glm::dot(e, e), std::max(best, 0.0), from, to, version_[from],
                version_[to], best_p});
  }

  bool valid(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) {
    // Link condition: the common neighbours of u and v are exactly the
    // third vertices of the faces on edge (u, v).
    auto& nu = s_nu_;
    auto& nv = s_nv_;
    auto& opposite = s_opp_;
    nu.clear(), nv.clear(), opposite.clear();
    if (vf_[u].size() + vf_[v].size() > kMaxValence) return false;  // keep fans from growing without bound
    for (std::uint32_t f : vf_[u]) {
      const glm::uvec3 t = m_.faces[f];
      bool has_v = false;
      for (int k = 0; k < 3; ++k) {
        if (t[k] != u) nu.push_back(t[k]);
        has_v = has_v || t[k] == v;
      }
      if (has_v)
        for (int k = 0; k < 3; ++k)
          if (t[k] != u && t[k] != v) opposite.push_back(t[k]);
    }
    if (opposite.empty()) return false;  // not an edge any more
    for (std::uint32_t f : vf_[v])
      for (int k = 0; k < 3; ++k)
        if (m_.faces[f][k] != v) nv.push_back(m_.faces[f][k]);
    std::sort(nu.begin(), nu.end());
    nu.erase(std::unique(nu.begin(), nu.end()), nu.end());
    std::sort(nv.begin(), nv.end());
    nv.erase(std::unique(nv.begin(), nv.end()), nv.end());
    std::sort(opposite.begin(), opposite.end());
    if (std::adjacent_find(opposite.begin(), opposite.end()) != opposite.end()) return false;  // non-manifold edge
    std::size_t common = 0;
    for (std::size_t i = 0, j = 0; i < nu.size() && j < nv.size();) {
      if (nu[i] < nv[j])
        ++i;
      else if (nv[j] < nu[i])
        ++j;
      else {
        if (nu[i] != v && nu[i] != u) ++common;
        ++i, ++j;
      }
    }
    if (common != opposite.size()) return false;
    // No flipped or degenerate faces, no duplicated face around v.
    auto& after = s_after_;
    after.clear();
    for (const std::uint32_t w : {u, v})
      for (std::uint32_t f : vf_[w]) {
        glm::uvec3 t = m_.faces[f];
        const bool has_u = t.x == u || t.y == u || t.z == u, has_v = t.x == v || t.y == v || t.z == v;
        if (has_u && has_v) continue;   // removed by the collapse
        if (w == v && has_u) continue;  // seen from u already
        const glm::dvec3 a0 = m_.positions[t.x], b0 = m_.positions[t.y], c0 = m_.positions[t.z];
        const glm::dvec3 n0 = glm::cross(b0 - a0, c0 - a0);
        for (int k = 0; k < 3; ++k)
          if (t[k] == u) t[k] = v;
        auto pos = [&](std::uint32_t i) { return i == v ? p : m_.positions[i]; };
        const glm::dvec3 n1 = glm::cross(pos(t.y) - pos(t.x), pos(t.z) - pos(t.x));
        const double l0 = glm::length(n0), l1 = glm::length(n1);
        if (!(l1 > 1e-12 * (l0 + 1e-300)) || !(l1 > 0)) return false;        // degenerate
        if (l0 > 0 && glm::dot(n0, n1) < cos_flip_ * l0 * l1) return false;  // flipped
        glm::uvec3 key = t;
        std::sort(&key.x, &key.x + 3);
        after.push_back(key);
      }
    std::sort(after.begin(), after.end(), [](const glm::uvec3& a, const glm::uvec3& b) {
      return a.x != b.x ? a.x < b.x : (a.y != b.y ? a.y < b.y : a.z < b.z);
    });
    return std::adjacent_find(after.begin(), after.end()) == after.end();
  }

  void collapse(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) {
    for (std::uint32_t f : vf_[u]) {
      glm::uvec3& t = m_.faces[f];
      if (t.x == v || t.y == v || t.z == v) {
        face_alive_[f] = 0;
        --alive_faces_;
        if (!piece_faces_.empty()) --piece_faces_[piece_of_[u]];  // a collapse stays inside its piece
        for (int k = 0; k < 3; ++k) {
          if (t[k] == u) continue;
          auto& l = vf_[t[k]];
          l.erase(std::remove(l.begin(), l.end(), f), l.end());
        }
      } else {
        for (int k = 0; k < 3; ++k)
          if (t[k] == u) t[k] = v;
        vf_[v].push_back(f);
      }
    }
    vf_[u].clear();
    vert_alive_[u] = 0;
    m_.positions[v] = p;
    q_[v] += q_[u];
    ++version_[v];
    // Edges around v changed cost: queue them again.
    std::vector<std::uint32_t> ring;
    for (std::uint32_t f : vf_[v])
      for (int k = 0; k < 3; ++k)
        if (m_.faces[f][k] != v) ring.push_back(m_.faces[f][k]);
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    // Only edges at v changed cost (others keep their quadrics and ends);
    // their old entries are stale by v's version. Validity of the others is
    // checked again when they come up.
    for (std::uint32_t w : ring) push(v, w);
  }

  void compact() {
    std::vector<std::uint32_t> remap(m_.vertex_count(), 0xffffffffu);
    Mesh out;
    out.materials = std::move(m_.materials);
    for (std::size_t f = 0; f < m_.face_count(); ++f) {
      if (!face_alive_[f]) continue;
      glm::uvec3 t = m_.faces[f];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& r = remap[t[k]];
        if (r == 0xffffffffu) {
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
    m_ = std::move(out);
    PANOPREP_DCHECK_MESH(m_);
  }

  Mesh& m_;
  const DecimateOptions& opt_;
  ViewingRegion viewing_;
  double cos_flip_;
  std::vector<std::vector<std::uint32_t>> vf_;
  std::vector<char> face_alive_, vert_alive_;
  std::vector<std::uint32_t> version_;
  std::vector<Quadric> q_;
  std::priority_queue<Candidate> heap_;
  static constexpr std::size_t kMaxValence = 40;
  std::vector<std::uint32_t> s_nu_, s_nv_, s_opp_;
  std::vector<glm::uvec3> s_after_;
  double tie_scale_ = 0;
  std::vector<std::uint32_t> piece_of_, piece_faces_;
  std::vector<double> piece_area_;
  std::vector<std::vector<std::uint32_t>> piece_vertices_;
  std::size_t alive_faces_ = 0;
};

}  // namespace

DecimateResult decimate(Mesh& mesh, const DecimateOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  Decimator d(mesh, opt);
  DecimateResult r = d.run();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace meshprep
