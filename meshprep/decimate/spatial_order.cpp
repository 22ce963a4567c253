#include "meshprep/decimate/spatial_order.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "meshprep/algo/radix_sort.h"
#include "meshprep/util/check.h"

namespace meshprep {

std::ostream& operator<<(std::ostream& os, const SpatialOrder& o) {
  std::size_t vmoved = 0, fmoved = 0;
  for (std::size_t i = 0; i < o.old_vertex.size(); ++i) vmoved += o.old_vertex[i] != i;
  for (std::size_t i = 0; i < o.old_face.size(); ++i) fmoved += o.old_face[i] != i;
  return os << "SpatialOrder[" << vmoved << " of " << o.old_vertex.size() << " vertices and " << fmoved << " of "
            << o.old_face.size() << " faces moved]";
}

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

/// The 16 low bits of x spread to every third bit (bit i to bit 3i).
std::uint64_t spread3(std::uint64_t x) {
  x &= 0xffff;
  x = (x | x << 16) & 0x0000ff0000ffull;
  x = (x | x << 8) & 0x00f00f00f00full;
  x = (x | x << 4) & 0x0c30c30c30c3ull;
  x = (x | x << 2) & 0x249249249249ull;
  return x;
}

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& old_of_new) {
  if (v.empty()) return;
  std::vector<T> out(old_of_new.size());
  tbb::parallel_for(std::size_t(0), old_of_new.size(), [&](std::size_t i) { out[i] = v[old_of_new[i]]; });
  v.swap(out);
}

}  // namespace

SpatialOrder sort_spatially(Mesh& m) {
  SpatialOrder o;
  const std::size_t nv = m.vertex_count(), nf = m.face_count();
  const Box3 box = m.bounds();
  glm::dvec3 scale(0.0);
  for (int k = 0; k < 3; ++k) {
    const double side = box.max[k] - box.min[k];
    scale[k] = side > 0 ? 65535.0 / side : 0.0;
  }
  struct Keyed {
    std::uint64_t key;
    std::uint32_t index;
  };
  std::vector<Keyed> items(nv), scratch;
  tbb::parallel_for(std::size_t(0), nv, [&](std::size_t i) {
    std::uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double q = std::clamp((m.positions[i][k] - box.min[k]) * scale[k], 0.0, 65535.0);
      code |= spread3(std::uint64_t(q)) << k;
    }
    items[i] = {code, std::uint32_t(i)};
  });
  radix_sort(
      items, scratch, [](const Keyed& k) { return k.key; }, 48);
  o.old_vertex.resize(nv);
  std::vector<std::uint32_t> new_of_old(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    o.old_vertex[i] = items[i].index;
    new_of_old[items[i].index] = std::uint32_t(i);
  }
  struct FaceKeyed {
    std::uint32_t key, index;
  };
  std::vector<FaceKeyed> fitems(nf), fscratch;
  for (std::size_t f = 0; f < nf; ++f) {
    const glm::uvec3 t = m.faces[f];
    fitems[f] = {std::min({new_of_old[t.x], new_of_old[t.y], new_of_old[t.z]}), std::uint32_t(f)};
  }
  radix_sort(fitems, fscratch, [](const FaceKeyed& k) { return k.key; });
  o.old_face.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) o.old_face[f] = fitems[f].index;
  apply_order(m, o);
  return o;
}

void apply_order(Mesh& m, const SpatialOrder& o) {
  const std::size_t nv = m.vertex_count(), nf = m.face_count();
  PANOPREP_CHECK_EQ(o.old_vertex.size(), nv);
  PANOPREP_CHECK_EQ(o.old_face.size(), nf);
  std::vector<std::uint32_t> new_of_old(nv, kNone);
  for (std::size_t i = 0; i < nv; ++i) new_of_old[o.old_vertex[i]] = std::uint32_t(i);
  for (std::size_t i = 0; i < nv; ++i) PANOPREP_CHECK(new_of_old[i] != kNone);  // a permutation
  permute(m.positions, o.old_vertex);
  permute(m.normals, o.old_vertex);
  permute(m.uv0, o.old_vertex);
  permute(m.colors, o.old_vertex);
  for (glm::uvec3& t : m.faces) t = glm::uvec3(new_of_old[t.x], new_of_old[t.y], new_of_old[t.z]);
  permute(m.faces, o.old_face);
  permute(m.face_source, o.old_face);
  permute(m.face_material, o.old_face);
  PANOPREP_DCHECK_MESH(m);
}

double spanning_faces(const Mesh& m, std::uint32_t block) {
  PANOPREP_CHECK_LT(0u, block);
  if (m.faces.empty()) return 0;
  std::size_t n = 0;
  for (const glm::uvec3& t : m.faces) n += t.x / block != t.y / block || t.x / block != t.z / block;
  return double(n) / double(m.faces.size());
}

}  // namespace meshprep
