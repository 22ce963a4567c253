#include "meshprep/stats.h"

#include <algorithm>
#include <ostream>
#include <unordered_map>

#include "meshprep/algo/disjoint_sets.h"
#include "meshprep/solids.h"

namespace meshprep {

std::vector<std::uint32_t> exact_position_weld(const std::vector<glm::dvec3>& positions, std::size_t* distinct) {
  struct Hash {
    std::size_t operator()(const glm::dvec3& p) const {
      auto h = [](double d) { return std::hash<double>()(d == 0.0 ? 0.0 : d); };  // -0 == +0
      return h(p.x) * 73856093u ^ h(p.y) * 19349663u ^ h(p.z) * 83492791u;
    }
  };
  std::unordered_map<glm::dvec3, std::uint32_t, Hash> first;
  first.reserve(positions.size());
  std::vector<std::uint32_t> remap(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    remap[i] = first.emplace(positions[i], static_cast<std::uint32_t>(i)).first->second;
  if (distinct) *distinct = first.size();
  return remap;
}

TopologyCounts count_topology(const std::vector<glm::uvec3>& faces, std::size_t vertex_count,
                              const std::vector<std::uint32_t>& remap) {
  auto rep = [&](std::uint32_t v) { return remap.empty() ? v : remap[v]; };
  TopologyCounts t;
  std::vector<char> used(vertex_count, 0);
  std::vector<std::uint64_t> edges;
  edges.reserve(faces.size() * 3);
  DisjointSets sets(vertex_count);
  for (const auto& f0 : faces) {
    const glm::uvec3 f(rep(f0.x), rep(f0.y), rep(f0.z));
    for (int k = 0; k < 3; ++k) {
      used[f[k]] = 1;
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      if (a == b) continue;  // a collapsed edge of a degenerate face
      edges.push_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
    sets.unite(f.x, f.y);
    sets.unite(f.x, f.z);
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const std::size_t n = j - i;
    if (n == 1)
      ++t.border_edges;
    else if (n > 2)
      ++t.non_manifold_edges;
    i = j;
  }
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (rep(static_cast<std::uint32_t>(v)) != v) continue;  // not a representative
    ++t.vertices;
    if (!used[v])
      ++t.unreferenced_vertices;
    else if (sets.find(static_cast<std::uint32_t>(v)) == v)
      ++t.components;
  }
  return t;
}

std::vector<std::uint32_t> face_pieces(const std::vector<glm::uvec3>& faces, std::size_t vertex_count,
                                       const std::vector<std::uint32_t>& remap, std::size_t* pieces) {
  auto rep = [&](std::uint32_t v) { return remap.empty() ? v : remap[v]; };
  DisjointSets sets(vertex_count);
  for (const auto& f : faces) {
    sets.unite(rep(f.x), rep(f.y));
    sets.unite(rep(f.x), rep(f.z));
  }
  constexpr std::uint32_t kUnset = 0xffffffffu;
  std::vector<std::uint32_t> id(vertex_count, kUnset), out(faces.size());
  std::uint32_t n = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::uint32_t r = sets.find(rep(faces[f].x));
    if (id[r] == kUnset) id[r] = n++;
    out[f] = id[r];
  }
  if (pieces) *pieces = n;
  return out;
}

MeshStats compute_stats(const Mesh& mesh) {
  MeshStats s;
  s.vertices = mesh.vertex_count();
  s.faces = mesh.face_count();
  s.materials = mesh.materials.size();
  s.bounds = mesh.bounds();
  s.has_normals = mesh.has_normals();
  s.has_uv0 = mesh.has_uv0();
  s.has_colors = mesh.has_colors();
  for (const auto& m : mesh.materials) s.textured_materials += m.has_texture();
  for (const auto& f : mesh.faces) {
    if (f.x == f.y || f.y == f.z || f.x == f.z) {
      ++s.degenerate_faces;
      continue;
    }
    const glm::dvec3 a = mesh.positions[f.x], b = mesh.positions[f.y], c = mesh.positions[f.z];
    if (glm::cross(b - a, c - a) == glm::dvec3(0.0)) ++s.degenerate_faces;
  }
  s.as_indexed = count_topology(mesh.faces, mesh.vertex_count());
  const std::vector<std::uint32_t> weld = exact_position_weld(mesh.positions);
  s.welded = count_topology(mesh.faces, mesh.vertex_count(), weld);
  Mesh welded;
  welded.positions = mesh.positions;
  welded.faces.reserve(mesh.face_count());
  for (const auto& f : mesh.faces) welded.faces.emplace_back(weld[f.x], weld[f.y], weld[f.z]);
  const Solids solids = find_solids(welded);
  s.welded_solids = solids.bounds.size();
  s.welded_faces_in_solids = solids.faces_in_solids;
  return s;
}

std::ostream& operator<<(std::ostream& os, const TopologyCounts& t) {
  return os << "TopologyCounts[" << t.vertices << " vertices (" << t.unreferenced_vertices << " unreferenced), "
            << t.components << " components, " << t.border_edges << " border edges, " << t.non_manifold_edges
            << " non-manifold edges]";
}

std::ostream& operator<<(std::ostream& os, const MeshStats& s) {
  os << "vertices            " << s.vertices << "\n"
     << "faces               " << s.faces << "\n"
     << "bounds              " << s.bounds << "\n"
     << "size                " << s.bounds.size().x << " x " << s.bounds.size().y << " x " << s.bounds.size().z
     << " m\n"
     << "materials           " << s.materials << " (" << s.textured_materials << " textured)\n"
     << "attributes         " << (s.has_normals ? " normals" : "") << (s.has_uv0 ? " uv0" : "")
     << (s.has_colors ? " colors" : "") << (!s.has_normals && !s.has_uv0 && !s.has_colors ? " none" : "") << "\n"
     << "degenerate faces    " << s.degenerate_faces << "\n";
  auto topo = [&](const char* name, const TopologyCounts& t) {
    os << name << "\n"
       << "  vertices          " << t.vertices << " (" << t.unreferenced_vertices << " unreferenced)\n"
       << "  components        " << t.components << "\n"
       << "  border edges      " << t.border_edges << "\n"
       << "  non-manifold edges"
       << " " << t.non_manifold_edges << "\n";
  };
  topo("as indexed:", s.as_indexed);
  topo("welded by position:", s.welded);
  return os << "  solids            " << s.welded_solids << " (" << s.welded_faces_in_solids
            << " faces; closed, normals out)\n";
}

}  // namespace meshprep
