#include "meshprep/clean.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <ostream>

#include "meshprep/algo/group_by.h"
#include "meshprep/stats.h"
#include "meshprep/util/check.h"

namespace meshprep {

std::ostream& operator<<(std::ostream& os, const CleanOptions& o) {
  return os << "CleanOptions[weld within " << o.weld_tolerance << " x the diagonal"
            << (o.remove_degenerate ? ", degenerate faces removed" : "")
            << (o.remove_duplicates ? ", duplicate faces removed" : "") << "]";
}

std::ostream& operator<<(std::ostream& os, const CleanReport& r) {
  return os << "CleanReport[" << r.input_vertices << " -> " << r.output_vertices << " vertices, " << r.input_faces
            << " -> " << r.output_faces << " faces; welded " << r.welded_vertices << ", degenerate "
            << r.degenerate_faces << ", duplicate " << r.duplicate_faces << ", unreferenced " << r.unreferenced_vertices
            << "]";
}

namespace {

constexpr std::uint32_t kEmpty = 0xffffffffu;

/// Vertices closer than `tol` to an earlier representative join the
/// lowest-indexed such representative. Representatives sit in a hash grid
/// (open addressing) of cells 32 tol wide: the tol-ball around a point meets
/// at most two a axis, and mostly one (1.2 lookups a vertex on average; each
/// is a cache miss in a large table, which is what this costs).
std::vector<std::uint32_t> weld_map(const std::vector<glm::dvec3>& pos, double tol) {
  if (tol <= 0) return exact_position_weld(pos);
  const std::size_t n = pos.size();
  std::vector<std::uint32_t> rep(n);
  if (n == 0) return rep;
  Box3 box;
  for (const auto& p : pos) box.extend(p);
  // Cells counted from the box's corner in 32 bits; cells grow (still
  // correct: the ball then meets at most two a axis) if the box holds more.
  const double cs = std::max(32 * tol, std::max({box.size().x, box.size().y, box.size().z}) / double(1 << 30));
  const glm::dvec3 origin = box.min - glm::dvec3(2 * cs);
  struct Slot {
    std::int32_t x = 0, y = 0, z = 0;
    std::uint32_t head = kEmpty, tail = kEmpty;  ///< representatives in the cell, in index order
  };
  std::size_t cap = 16;
  while (cap < 2 * n) cap *= 2;
  std::vector<Slot> table(cap);
  std::vector<std::uint32_t> next(n, kEmpty);
  const double tol2 = tol * tol;
  auto hash = [](std::int32_t x, std::int32_t y, std::int32_t z) {
    // splitmix64's finaliser over the packed cell: grids of vertices make
    // regular cell patterns that a plain xor of products clusters.
    std::uint64_t h = (std::uint64_t(std::uint32_t(x)) * 0x9E3779B97F4A7C15ull) ^
                      (std::uint64_t(std::uint32_t(y)) << 21) ^ (std::uint64_t(std::uint32_t(z)) << 42) ^
                      std::uint64_t(std::uint32_t(z));
    h ^= h >> 30, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 27, h *= 0x94D049BB133111EBull, h ^= h >> 31;
    return h;
  };
  auto cell = [&](const glm::dvec3& p, int k) { return std::int32_t(std::floor((p[k] - origin[k]) / cs)); };
  auto slot = [&](std::int32_t x, std::int32_t y, std::int32_t z) -> Slot& {
    for (std::size_t i = hash(x, y, z) & (cap - 1);; i = (i + 1) & (cap - 1)) {
      Slot& s = table[i];
      if (s.head == kEmpty || (s.x == x && s.y == y && s.z == z)) return s;
    }
  };

  constexpr std::size_t kAhead = 16;  // each lookup is a cache miss in a large table: load a few vertices ahead
  for (std::size_t i = 0; i < n; ++i) {
    if (i + kAhead < n) {
      const glm::dvec3& q = pos[i + kAhead];
      __builtin_prefetch(&table[hash(cell(q, 0), cell(q, 1), cell(q, 2)) & (cap - 1)]);
    }
    const glm::dvec3 p = pos[i];
    std::uint32_t found = kEmpty;
    glm::ivec3 lo, hi, own;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::int32_t(std::floor((p[k] - tol - origin[k]) / cs));
      hi[k] = std::int32_t(std::floor((p[k] + tol - origin[k]) / cs));
      own[k] = cell(p, k);
    }
    for (std::int32_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int32_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int32_t z = lo[2]; z <= hi[2]; ++z) {
          const Slot& s = slot(x, y, z);
          for (std::uint32_t j = s.head; j != kEmpty && j < found; j = next[j]) {
            const glm::dvec3 d = pos[j] - p;
            if (glm::dot(d, d) <= tol2) found = j;
          }
        }
    if (found != kEmpty) {
      rep[i] = found;
      continue;
    }
    rep[i] = std::uint32_t(i);  // a new representative, in the cell of its own position
    Slot& s = slot(own.x, own.y, own.z);
    if (s.head == kEmpty) {
      s.x = own.x, s.y = own.y, s.z = own.z;
      s.head = std::uint32_t(i);
    } else {
      next[s.tail] = std::uint32_t(i);
    }
    s.tail = std::uint32_t(i);
  }
  return rep;
}

}  // namespace

CleanReport clean(Mesh& m, const CleanOptions& opt) {
  CleanReport r;
  r.input_vertices = m.vertex_count();
  r.input_faces = m.face_count();
  const double tol = opt.weld_tolerance * m.bounds().diagonal();
  const std::vector<std::uint32_t> rep = weld_map(m.positions, tol);
  for (std::size_t i = 0; i < rep.size(); ++i) r.welded_vertices += rep[i] != i;

  // Faces after the weld, then duplicates found among the faces that share
  // their smallest vertex (a bucket per vertex: no hashing of triples).
  const std::size_t nf = m.face_count(), nv = m.vertex_count();
  std::vector<glm::uvec3> key(nf);
  std::vector<char> keep(nf, 1);
  for (std::size_t f = 0; f < nf; ++f) {
    const glm::uvec3 g(rep[m.faces[f].x], rep[m.faces[f].y], rep[m.faces[f].z]);
    key[f] = g;
    if (opt.remove_degenerate) {
      const glm::dvec3 a = m.positions[g.x];
      if (g.x == g.y || g.y == g.z || g.x == g.z ||
          glm::cross(m.positions[g.y] - a, m.positions[g.z] - a) == glm::dvec3(0.0)) {
        ++r.degenerate_faces;
        keep[f] = 0;
      }
    }
  }
  if (opt.remove_duplicates) {
    std::vector<glm::uvec3> sorted(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      sorted[f] = key[f];
      std::sort(&sorted[f].x, &sorted[f].x + 3);
    }
    const Groups by_vertex = group_by(nf, nv, [&](std::size_t f) { return keep[f] ? sorted[f].x : kNoGroup; });
    const std::vector<std::uint32_t>& start = by_vertex.start;
    const std::vector<std::uint32_t>& bucket = by_vertex.items;  // in face order within a bucket
    for (std::size_t v = 0; v < nv; ++v)
      for (std::uint32_t i = start[v]; i < start[v + 1]; ++i)
        for (std::uint32_t j = start[v]; j < i; ++j)
          if (keep[bucket[j]] && sorted[bucket[j]] == sorted[bucket[i]]) {
            ++r.duplicate_faces;  // the first of equal faces is kept
            keep[bucket[i]] = 0;
            break;
          }
  }
  std::vector<glm::uvec3> faces;
  std::vector<std::uint32_t> mats, srcs;
  faces.reserve(nf);
  srcs.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!keep[f]) continue;
    faces.push_back(key[f]);
    if (m.has_face_materials()) mats.push_back(m.face_material[f]);
    srcs.push_back(m.face_source[f]);
  }
  // Compact the vertices the remaining faces use, in their first order.
  std::vector<std::uint32_t> remap(m.vertex_count(), kNoMaterial);
  std::uint32_t next = 0;
  Mesh out;
  out.positions.reserve(nv);
  if (m.has_normals()) out.normals.reserve(nv);
  if (m.has_uv0()) out.uv0.reserve(nv);
  if (m.has_colors()) out.colors.reserve(nv);
  for (auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& v = remap[f[k]];
      if (v == kNoMaterial) {
        v = next++;
        out.positions.push_back(m.positions[f[k]]);
        if (m.has_normals()) out.normals.push_back(m.normals[f[k]]);
        if (m.has_uv0()) out.uv0.push_back(m.uv0[f[k]]);
        if (m.has_colors()) out.colors.push_back(m.colors[f[k]]);
      }
      f[k] = v;
    }
  std::size_t referenced_reps = 0;
  for (std::size_t i = 0; i < rep.size(); ++i) referenced_reps += rep[i] == i;
  r.unreferenced_vertices = referenced_reps - out.positions.size();
  out.faces = std::move(faces);
  out.face_material = std::move(mats);
  out.face_source = std::move(srcs);
  out.materials = std::move(m.materials);
  m = std::move(out);
  PANOPREP_DCHECK_MESH(m);
  r.output_vertices = m.vertex_count();
  r.output_faces = m.face_count();
  return r;
}

}  // namespace meshprep
