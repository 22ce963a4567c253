#include "meshprep/clean.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <ostream>
#include <unordered_map>

#include "meshprep/stats.h"
#include "meshprep/util/check.h"

namespace meshprep {

std::ostream& operator<<(std::ostream& os, const CleanReport& r) {
  return os << "CleanReport[" << r.input_vertices << " -> " << r.output_vertices << " vertices, " << r.input_faces
            << " -> " << r.output_faces << " faces; welded " << r.welded_vertices << ", degenerate "
            << r.degenerate_faces << ", duplicate " << r.duplicate_faces << ", unreferenced " << r.unreferenced_vertices
            << "]";
}

namespace {

/// Union of vertices closer than `tol`, through a grid of cell size `tol`:
/// each vertex is compared with the vertices of its 27 neighbouring cells.
std::vector<std::uint32_t> weld_map(const std::vector<glm::dvec3>& pos, double tol) {
  const std::size_t n = pos.size();
  std::vector<std::uint32_t> rep(n);
  std::iota(rep.begin(), rep.end(), 0u);
  if (tol <= 0) return exact_position_weld(pos);
  struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
      return std::size_t(c[0] * 73856093ll ^ c[1] * 19349663ll ^ c[2] * 83492791ll);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(n);
  auto cell = [&](const glm::dvec3& p) {
    return std::array<std::int64_t, 3>{std::int64_t(std::floor(p.x / tol)), std::int64_t(std::floor(p.y / tol)),
                                       std::int64_t(std::floor(p.z / tol))};
  };
  const double tol2 = tol * tol;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell(pos[i]);
    std::uint32_t found = std::uint32_t(i);
    for (int dx = -1; dx <= 1 && found == i; ++dx)
      for (int dy = -1; dy <= 1 && found == i; ++dy)
        for (int dz = -1; dz <= 1 && found == i; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            const glm::dvec3 d = pos[j] - pos[i];
            if (glm::dot(d, d) <= tol2) {
              found = j;
              break;
            }
          }
        }
    rep[i] = found;
    if (found == i) grid[c].push_back(std::uint32_t(i));  // only representatives are searched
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

  std::vector<glm::uvec3> faces;
  std::vector<std::uint32_t> mats, srcs;
  faces.reserve(m.face_count());
  struct FaceHash {
    std::size_t operator()(const glm::uvec3& f) const {
      return std::size_t(f.x) * 73856093u ^ std::size_t(f.y) * 19349663u ^ std::size_t(f.z) * 83492791u;
    }
  };
  std::unordered_map<glm::uvec3, std::uint32_t, FaceHash> seen;
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    const glm::uvec3 g(rep[m.faces[f].x], rep[m.faces[f].y], rep[m.faces[f].z]);
    if (opt.remove_degenerate) {
      if (g.x == g.y || g.y == g.z || g.x == g.z) {
        ++r.degenerate_faces;
        continue;
      }
      const glm::dvec3 a = m.positions[g.x];
      if (glm::cross(m.positions[g.y] - a, m.positions[g.z] - a) == glm::dvec3(0.0)) {
        ++r.degenerate_faces;
        continue;
      }
    }
    if (opt.remove_duplicates) {
      glm::uvec3 key = g;
      std::sort(&key.x, &key.x + 3);
      if (!seen.emplace(key, std::uint32_t(f)).second) {
        ++r.duplicate_faces;
        continue;
      }
    }
    faces.push_back(g);
    if (m.has_face_materials()) mats.push_back(m.face_material[f]);
    srcs.push_back(m.face_source[f]);
  }
  // Compact the vertices the remaining faces use, in their first order.
  std::vector<std::uint32_t> remap(m.vertex_count(), kNoMaterial);
  std::uint32_t next = 0;
  Mesh out;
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
