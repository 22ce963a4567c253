#include "meshprep/viewing_region.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshprep {

double ViewingRegion::distance2(const glm::dvec3& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : points) best = std::min(best, glm::dot(p - q, p - q));
  for (const auto& [lo, hi] : boxes) {
    const glm::dvec3 d = p - glm::clamp(p, lo, hi);
    best = std::min(best, glm::dot(d, d));
  }
  return best;
}

double ViewingRegion::distance(const glm::dvec3& p) const { return std::sqrt(distance2(p)); }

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

ContourEyes::ContourEyes(const ViewingRegion& region, double spacing) : boxes(region.boxes) {
  auto add = [&](const glm::dvec3& e, double w) {
    x.push_back(e.x), y.push_back(e.y), z.push_back(e.z), weight.push_back(w);
  };
  for (const glm::dvec3& p : region.points) add(p, 1.0);
  box_start.assign(1, size());
  spacing = std::max(spacing, 1e-3);
  for (const auto& [lo, hi] : boxes) {
    glm::ivec3 n;
    for (int k = 0; k < 3; ++k) n[k] = 1 + int(std::min(64.0, std::floor((hi[k] - lo[k]) / spacing + 0.5)));
    for (int i = 0; i < n.x; ++i)
      for (int j = 0; j < n.y; ++j)
        for (int k = 0; k < n.z; ++k) {
          const glm::dvec3 t(n.x > 1 ? double(i) / (n.x - 1) : 0.5, n.y > 1 ? double(j) / (n.y - 1) : 0.5,
                             n.z > 1 ? double(k) / (n.z - 1) : 0.5);
          add(lo + t * (hi - lo), 9.0 / (n.x * n.y * n.z));
        }
    box_start.push_back(size());
  }
}

void ContourEyes::facing(const glm::dvec3& n, const glm::dvec3& a, std::uint64_t* words) const {
  const double na = glm::dot(n, a);
  auto test = [&](std::size_t i) {
    words[i / 64] |= std::uint64_t(n.x * x[i] + n.y * y[i] + n.z * z[i] < na) << (i % 64);
  };
  for (std::size_t i = 0; i < box_start[0]; ++i) test(i);
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const auto& [lo, hi] = boxes[b];
    // n . x over the box lies in [c - r, c + r]; within a rounding margin
    // of the plane, each eye's own test decides.
    const double c = glm::dot(n, 0.5 * (lo + hi)), r = 0.5 * glm::dot(glm::abs(n), hi - lo);
    const double margin = 1e-9 * (std::abs(na) + std::abs(c) + r);
    if (c + r < na - margin) {
      for (std::size_t i = box_start[b]; i < box_start[b + 1]; ++i) words[i / 64] |= std::uint64_t(1) << (i % 64);
    } else if (!(c - r > na + margin)) {
      for (std::size_t i = box_start[b]; i < box_start[b + 1]; ++i) test(i);
    }
  }
}

}  // namespace meshprep
