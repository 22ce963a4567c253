#include "meshprep/manifold.h"

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "meshprep/util/check.h"
#include "meshprep/util/group_by.h"

namespace meshprep {

namespace {

/// Fans around one vertex, found again wherever they are needed (a few
/// faces a vertex: cheaper than storing a label a corner).
class FanFinder {
 public:
  /// Labels the corners `corners[0..k)` of vertex v (corner c is face c / 3,
  /// slot c % 3) by fan, 0 for the fan of the first; returns the fan count.
  std::uint32_t find(const std::vector<glm::uvec3>& faces, std::uint32_t v, const std::uint32_t* corners,
                     std::size_t k) {
    parent_.resize(k);
    std::iota(parent_.begin(), parent_.end(), 0u);
    edges_.clear();
    for (std::size_t i = 0; i < k; ++i) {
      const glm::uvec3& t = faces[corners[i] / 3];
      for (int s = 0; s < 3; ++s)
        if (t[s] != v) edges_.push_back({t[s], static_cast<std::uint32_t>(i)});
    }
    std::sort(edges_.begin(), edges_.end());
    // Edge (v, w) joins its two faces when exactly two have it.
    for (std::size_t i = 0; i < edges_.size();) {
      std::size_t j = i + 1;
      while (j < edges_.size() && edges_[j].first == edges_[i].first) ++j;
      if (j - i == 2) unite(edges_[i].second, edges_[i + 1].second);
      i = j;
    }
    labels_.assign(k, kNoGroup);
    std::uint32_t fans = 0;
    for (std::size_t i = 0; i < k; ++i) {
      const std::uint32_t r = root(static_cast<std::uint32_t>(i));
      if (labels_[r] == kNoGroup) labels_[r] = fans++;
      labels_[i] = labels_[r];
    }
    return fans;
  }
  std::uint32_t label(std::size_t i) const { return labels_[i]; }

 private:
  std::uint32_t root(std::uint32_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = root(a), b = root(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

  std::vector<std::uint32_t> parent_, labels_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_;  ///< (w, corner's index)
};

template <class T>
void append_copies(std::vector<T>& attr, const std::vector<std::uint32_t>& copy_of) {
  if (attr.empty()) return;
  const std::size_t n = attr.size();
  attr.resize(n + copy_of.size());
  for (std::size_t i = 0; i < copy_of.size(); ++i) attr[n + i] = attr[copy_of[i]];
}

/// Corners grouped by vertex, and each vertex's fans beyond its first
/// (prefix sums: the copies of vertex v are extra[v] .. extra[v + 1]).
struct FanCounts {
  Groups by_vertex;
  std::vector<std::uint32_t> extra;
  ManifoldSplit counts;
};

FanCounts count_fans(const Mesh& mesh) {
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  PANOPREP_CHECK_LE(3 * nf, std::size_t(kNoGroup));
  FanCounts out;
  // Corners grouped by vertex, in increasing face order.
  out.by_vertex = group_by(3 * nf, nv, [&](std::size_t c) { return mesh.faces[c / 3][c % 3]; });
  const Groups& by_vertex = out.by_vertex;
  std::vector<std::uint32_t>& extra = out.extra;
  extra.assign(nv + 1, 0);
  const tbb::blocked_range<std::uint32_t> all(0, static_cast<std::uint32_t>(nv), 4096);
  tbb::parallel_for(all, [&](const tbb::blocked_range<std::uint32_t>& r) {
    FanFinder fans;
    for (std::uint32_t v = r.begin(); v != r.end(); ++v) {
      const std::uint32_t b = by_vertex.start[v], e = by_vertex.start[v + 1];
      if (e - b > 1) extra[v + 1] = fans.find(mesh.faces, v, by_vertex.items.data() + b, e - b) - 1;
    }
  });
  for (std::size_t v = 0; v < nv; ++v) {
    out.counts.vertices_split += extra[v + 1] > 0;
    extra[v + 1] += extra[v];
  }
  out.counts.vertices_added = extra[nv];
  return out;
}

}  // namespace

ManifoldSplit count_non_manifold_vertices(const Mesh& mesh) { return count_fans(mesh).counts; }

ManifoldSplit split_non_manifold_vertices(Mesh& mesh) {
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.vertex_count());
  const FanCounts fc = count_fans(mesh);
  const ManifoldSplit out = fc.counts;
  if (out.vertices_added == 0) return out;
  const Groups& by_vertex = fc.by_vertex;
  const std::vector<std::uint32_t>& extra = fc.extra;
  // Split vertices are few: found again serially, and the faces rewritten
  // only after every fan is known (a rewrite would change the edges a later
  // vertex's fans are found by).
  std::vector<std::uint32_t> copy_of(out.vertices_added);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> rewrites;  // (corner, new vertex)
  FanFinder fans;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (extra[v + 1] == extra[v]) continue;
    const std::uint32_t b = by_vertex.start[v], e = by_vertex.start[v + 1];
    fans.find(mesh.faces, v, by_vertex.items.data() + b, e - b);
    for (std::uint32_t i = 0; i < e - b; ++i)
      if (const std::uint32_t fan = fans.label(i); fan > 0) {
        const std::uint32_t copy = extra[v] + fan - 1;
        copy_of[copy] = v;
        rewrites.push_back({by_vertex.items[b + i], static_cast<std::uint32_t>(nv + copy)});
      }
  }
  for (const auto& [c, w] : rewrites) mesh.faces[c / 3][c % 3] = w;
  append_copies(mesh.positions, copy_of);
  append_copies(mesh.normals, copy_of);
  append_copies(mesh.uv0, copy_of);
  append_copies(mesh.colors, copy_of);
  PANOPREP_DCHECK_MESH(mesh);
  return out;
}

}  // namespace meshprep
