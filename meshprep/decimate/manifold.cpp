#include "meshprep/decimate/manifold.h"

#include <algorithm>
#include <ostream>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "meshprep/algo/disjoint_sets.h"
#include "meshprep/algo/group_by.h"
#include "meshprep/util/check.h"

namespace meshprep {

std::ostream& operator<<(std::ostream& os, const ManifoldSplit& s) {
  return os << "ManifoldSplit[" << s.vertices_split << " vertices split, " << s.vertices_added << " added]";
}

namespace {

/// Fans around one vertex, found again wherever they are needed (a few
/// faces a vertex: cheaper than storing a label a corner). Small and
/// allocation-free in the usual case: this runs for every vertex.
class FanFinder {
 public:
  /// Labels the faces `around[0..k)` of vertex v by fan, 0 for the fan of
  /// the first; returns the fan count.
  std::uint32_t find(const std::vector<glm::uvec3>& faces, std::uint32_t v, const std::uint32_t* around,
                     std::size_t k) {
    sets_.reset(k);
    labels_.resize(k);
    edges_.resize(2 * k);
    std::size_t n = 0;
    for (std::size_t i = 0; i < k; ++i) {
      const glm::uvec3& t = faces[around[i]];
      for (int s = 0; s < 3; ++s)
        if (t[s] != v) edges_[n++] = std::uint64_t(t[s]) << 32 | i;  // (w, face's index in around)
    }
    // Insertion sort: a dozen keys a vertex.
    for (std::size_t i = 1; i < n; ++i) {
      const std::uint64_t e = edges_[i];
      std::size_t j = i;
      for (; j > 0 && edges_[j - 1] > e; --j) edges_[j] = edges_[j - 1];
      edges_[j] = e;
    }
    // Edge (v, w) joins its two faces when exactly two have it.
    for (std::size_t i = 0; i < n;) {
      std::size_t j = i + 1;
      while (j < n && edges_[j] >> 32 == edges_[i] >> 32) ++j;
      if (j - i == 2) sets_.unite(std::uint32_t(edges_[i]), std::uint32_t(edges_[i + 1]));
      i = j;
    }
    std::uint32_t fans = 0;
    for (std::size_t i = 0; i < k; ++i) {
      const std::uint32_t r = sets_.find(static_cast<std::uint32_t>(i));
      labels_[i] = r == i ? fans++ : labels_[r];  // a root is its fan's lowest face: labelled first
    }
    return fans;
  }
  std::uint32_t label(std::size_t i) const { return labels_[i]; }

 private:
  DisjointSets sets_;
  std::vector<std::uint32_t> labels_;
  std::vector<std::uint64_t> edges_;
};

template <class T>
void append_copies(std::vector<T>& attr, const std::vector<std::uint32_t>& copy_of) {
  if (attr.empty()) return;
  const std::size_t n = attr.size();
  attr.resize(n + copy_of.size());
  for (std::size_t i = 0; i < copy_of.size(); ++i) attr[n + i] = attr[copy_of[i]];
}

/// The vertices with more than one fan, in order, with their fan counts.
std::vector<std::pair<std::uint32_t, std::uint32_t>> find_split_vertices(const Mesh& mesh, const VertexFaces& around) {
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.vertex_count());
  PANOPREP_CHECK_EQ(around.start.size(), std::size_t(nv) + 1);
  constexpr std::uint32_t kChunk = 4096;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found((nv + kChunk - 1) / kChunk);
  tbb::parallel_for(std::uint32_t(0), std::uint32_t(found.size()), [&](std::uint32_t c) {
    FanFinder fans;
    for (std::uint32_t v = c * kChunk; v < std::min(nv, (c + 1) * kChunk); ++v) {
      const std::uint32_t b = around.start[v], e = around.start[v + 1];
      if (e - b < 2) continue;
      if (const std::uint32_t n = fans.find(mesh.faces, v, around.faces + b, e - b); n > 1) found[c].push_back({v, n});
    }
  });
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  return all;
}

/// Faces around each vertex, in increasing order (corners grouped by vertex).
Groups faces_around(const Mesh& mesh) {
  PANOPREP_CHECK_LE(3 * mesh.face_count(), std::size_t(kNoGroup));
  Groups g =
      group_by(3 * mesh.face_count(), mesh.vertex_count(), [&](std::size_t c) { return mesh.faces[c / 3][c % 3]; });
  for (std::uint32_t& c : g.items) c /= 3;
  return g;
}

}  // namespace

ManifoldSplit count_non_manifold_vertices(const Mesh& mesh) {
  const Groups g = faces_around(mesh);
  ManifoldSplit out;
  for (const auto& [v, fans] : find_split_vertices(mesh, {g.start, g.items.data()})) {
    ++out.vertices_split;
    out.vertices_added += fans - 1;
  }
  return out;
}

ManifoldSplit split_non_manifold_vertices(Mesh& mesh) {
  const Groups g = faces_around(mesh);
  return split_non_manifold_vertices(mesh, {g.start, g.items.data()});
}

ManifoldSplit split_non_manifold_vertices(Mesh& mesh, const VertexFaces& around) {
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.vertex_count());
  const auto split = find_split_vertices(mesh, around);
  ManifoldSplit out;
  if (split.empty()) return out;
  // Split vertices are few: their fans are found again serially, and the
  // faces rewritten only after every fan is known (a rewrite would change
  // the edges a later vertex's fans are found by).
  std::vector<std::uint32_t> copy_of;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> rewrites;  // (corner, new vertex)
  FanFinder fans;
  for (const auto& [v, n] : split) {
    const std::uint32_t b = around.start[v], e = around.start[v + 1];
    fans.find(mesh.faces, v, around.faces + b, e - b);
    const auto first_copy = static_cast<std::uint32_t>(nv + copy_of.size());
    for (std::uint32_t fan = 1; fan < n; ++fan) copy_of.push_back(v);
    for (std::uint32_t i = 0; i < e - b; ++i)
      if (const std::uint32_t fan = fans.label(i); fan > 0) {
        const std::uint32_t f = around.faces[b + i];
        const glm::uvec3& t = mesh.faces[f];
        const std::uint32_t slot = t.x == v ? 0 : t.y == v ? 1 : 2;
        rewrites.push_back({3 * f + slot, first_copy + fan - 1});
      }
    ++out.vertices_split;
  }
  out.vertices_added = copy_of.size();
  for (const auto& [c, w] : rewrites) mesh.faces[c / 3][c % 3] = w;
  append_copies(mesh.positions, copy_of);
  append_copies(mesh.normals, copy_of);
  append_copies(mesh.uv0, copy_of);
  append_copies(mesh.colors, copy_of);
  PANOPREP_DCHECK_MESH(mesh);
  return out;
}

}  // namespace meshprep
