#include "projector/pipeline/fallback_authoring.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "projector/raytrace/ray_scene.h"
#include "projector/render/materials.h"

namespace projector {

FallbackAuthoringResult author_fallbacks(const meshprep::Mesh& simple, const meshprep::Mesh& dense,
                                         const Layout& layout, const FallbackAuthoringOptions& opt) {
  const RayScene ss(simple), sd(dense);
  const MaterialSampler mats(dense);
  const double extent = sd.extent();
  const double search = opt.search_distance >= 0 ? opt.search_distance : kFallbackSearchPerExtent * extent;
  const std::size_t nf = simple.face_count();
  std::vector<int> best_probe(nf, -1);
  std::vector<glm::vec3> color(nf, glm::vec3(0.5f));
  std::vector<char> from_dense(nf, 0);
  tbb::parallel_for(std::size_t(0), nf, [&](std::size_t f) {
    const glm::uvec3 t = simple.faces[f];
    const glm::dvec3 a = simple.positions[t.x], b = simple.positions[t.y], c = simple.positions[t.z];
    glm::dvec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    if (!(len > 0)) return;
    n /= len;
    const glm::dvec3 centroid = (a + b + c) / 3.0;
    std::vector<int> votes(layout.probes.size(), 0);
    glm::vec3 acc(0.0f);
    int found = 0;
    for (int s = 0; s < std::max(1, opt.samples_per_face); ++s) {
      const glm::dvec3 corner = s == 0 ? centroid : (s % 3 == 1 ? a : (s % 3 == 2 ? b : c));
      const glm::dvec3 p = s == 0 ? centroid : 0.5 * (centroid + corner);
      // Best probe here: visible, on the front side, smallest footprint.
      double best = 1e300;
      int bk = -1;
      for (std::size_t k = 0; k < layout.probes.size(); ++k) {
        const glm::dvec3 v = p - layout.probes[k].position;
        const double dist = glm::length(v);
        if (!(dist > 1e-9 * extent)) continue;
        const glm::dvec3 d = v / dist;
        const double cos_inc = std::abs(glm::dot(n, d));  // two-sided: the side the probe faces
        if (cos_inc < 1e-3) continue;
        const float eps = static_cast<float>(1e-4 * (1e-2 * extent + dist));
        if (ss.occluded(layout.probes[k].position, d, 0.0f, static_cast<float>(dist) - eps)) continue;
        const double footprint = dist / std::max(cos_inc, 0.05);
        if (footprint < best) best = footprint, bk = static_cast<int>(k);
      }
      if (bk >= 0) ++votes[bk];
      // Colour from the dense surface nearest along the normal, either way.
      for (const double sign : {1.0, -1.0}) {
        const double off = 1e-3 * (1e-2 * extent + glm::length(p - sd.origin()));
        const Hit h = sd.intersect(p - sign * n * search, sign * n, 0.0f, static_cast<float>(2 * search + off));
        if (h.hit()) {
          acc += glm::vec3(mats.albedo(h));
          ++found;
          break;
        }
      }
    }
    int bk = -1, bv = 0;
    for (std::size_t k = 0; k < votes.size(); ++k)
      if (votes[k] > bv) bv = votes[k], bk = static_cast<int>(k);
    best_probe[f] = bk;
    if (found) {
      color[f] = acc / float(found);
      from_dense[f] = 1;
    }
  });
  FallbackAuthoringResult r;
  meshprep::Mesh& m = r.mesh;
  m.materials = simple.materials;
  m.positions.reserve(3 * nf);
  m.colors.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const float alpha = best_probe[f] >= 0 && best_probe[f] < 254 ? (best_probe[f] + 1) / 255.0f : 1.0f;
    const auto v0 = static_cast<std::uint32_t>(m.positions.size());
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t vi = simple.faces[f][k];
      m.positions.push_back(simple.positions[vi]);
      if (simple.has_uv0()) m.uv0.push_back(simple.uv0[vi]);
      m.colors.emplace_back(color[f], alpha);
    }
    m.faces.emplace_back(v0, v0 + 1, v0 + 2);
    m.face_source.push_back(simple.face_source[f]);
    if (simple.has_face_materials()) m.face_material.push_back(simple.face_material[f]);
    r.unseen_faces += best_probe[f] < 0;
    r.colored_from_dense += from_dense[f];
  }
  m.validate();
  return r;
}

}  // namespace projector
