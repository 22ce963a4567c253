#include "projector/scene/viewing_region.h"

#include "meshprep/algo/random.h"

namespace projector {

std::vector<glm::dvec3> sample_viewing_region(const Layout& layout, int n, std::uint64_t s) {
  const std::vector<Volume> region = layout.viewing_region();
  std::vector<glm::dvec3> out;
  meshprep::Xorshift64 rng(s);
  auto uniform = [&] { return rng.uniform(); };
  for (int i = 0; i < n && !region.empty(); ++i) {
    const Volume& v = region[static_cast<std::size_t>(uniform() * region.size()) % region.size()];
    out.push_back(v.min + (v.max - v.min) * glm::dvec3(uniform(), uniform(), uniform()));
  }
  return out;
}

meshprep::ViewingRegion to_viewing_region(const Layout& l) {
  meshprep::ViewingRegion r;
  for (const auto& p : l.probes) r.points.push_back(p.position);
  for (const auto& v : l.views) r.points.push_back(v);
  for (const auto& v : l.viewing_region()) r.boxes.emplace_back(v.min, v.max);
  return r;
}

}  // namespace projector
