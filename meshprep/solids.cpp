#include "meshprep/solids.h"

#include <tbb/parallel_for.h>

#include <ostream>

#include "meshprep/algo/disjoint_sets.h"
#include "meshprep/algo/group_by.h"

namespace meshprep {

std::ostream& operator<<(std::ostream& os, const Solids& s) {
  return os << "Solids[" << s.bounds.size() << " solids, " << s.faces_in_solids << " of " << s.face_solid.size()
            << " faces]";
}

Solids find_solids(const Mesh& m) {
  constexpr std::uint32_t kNone = Solids::kNotSolid;
  const std::size_t nf = m.face_count(), nv = m.vertex_count();
  // The faces at each vertex (a face with a repeated vertex is there twice).
  const Groups around = group_by(3 * nf, nv, [&](std::size_t i) { return m.faces[i / 3][int(i % 3)]; });
  // Per face and edge k (t[k] to t[k + 1]): the one other face that runs
  // it back, else kNone (a border, more than two faces, or a neighbour
  // running it the same way: not consistently oriented).
  std::vector<std::uint32_t> across(3 * nf, kNone);
  std::vector<char> open(nf, 0);
  tbb::parallel_for(std::size_t(0), nf, [&](std::size_t f) {
    const glm::uvec3 t = m.faces[f];
    if (t.x == t.y || t.y == t.z || t.x == t.z) {
      open[f] = 1;
      return;
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      std::uint32_t partner = kNone;
      int same = 0, back = 0;
      for (std::uint32_t j = around.start[a]; j < around.start[a + 1]; ++j) {
        // Corner kk of face g is a: the edge out of it runs a to b the
        // same way, the edge into it b to a.
        const std::uint32_t g = around.items[j] / 3, kk = around.items[j] % 3;
        if (g == f) continue;
        const glm::uvec3 s = m.faces[g];
        same += s[(kk + 1) % 3] == b;
        if (s[(kk + 2) % 3] == b) ++back, partner = g;
      }
      if (same == 0 && back == 1)
        across[3 * f + k] = partner;
      else
        open[f] = 1;
    }
  });
  DisjointSets parts(nf);
  for (std::size_t i = 0; i < 3 * nf; ++i)
    if (across[i] != kNone) parts.unite(std::uint32_t(i / 3), across[i]);
  // Parts numbered in the order of their first face; per part: open,
  // bounds, then the signed volume about the bounds' centre (far from the
  // origin the products keep their digits).
  std::vector<std::uint32_t> part(nf), number(nf, kNone);
  std::uint32_t n_parts = 0;
  for (std::uint32_t f = 0; f < nf; ++f) {
    std::uint32_t& n = number[parts.find(f)];
    if (n == kNone) n = n_parts++;
    part[f] = n;
  }
  std::vector<char> part_open(n_parts, 0);
  std::vector<Box3> box(n_parts);
  for (std::uint32_t f = 0; f < nf; ++f) {
    part_open[part[f]] |= open[f];
    for (int k = 0; k < 3; ++k) box[part[f]].extend(m.positions[m.faces[f][k]]);
  }
  std::vector<double> volume(n_parts, 0.0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t p = part[f];
    if (part_open[p]) continue;
    const glm::dvec3 c = box[p].center();
    const glm::uvec3 t = m.faces[f];
    volume[p] += glm::dot(m.positions[t.x] - c, glm::cross(m.positions[t.y] - c, m.positions[t.z] - c));
  }
  Solids s;
  std::vector<std::uint32_t> id(n_parts, kNone);
  for (std::uint32_t p = 0; p < n_parts; ++p)
    if (!part_open[p] && volume[p] > 0) {
      id[p] = static_cast<std::uint32_t>(s.bounds.size());
      s.bounds.push_back(box[p]);
    }
  s.face_solid.resize(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    s.face_solid[f] = id[part[f]];
    s.faces_in_solids += id[part[f]] != kNone;
  }
  return s;
}

}  // namespace meshprep
