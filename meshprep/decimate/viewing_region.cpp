#include "meshprep/decimate/viewing_region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

namespace meshprep {

namespace {
/// The smaller of `best` and the squared distance from p to the nearest box.
double nearest_box2(const std::vector<std::pair<glm::dvec3, glm::dvec3>>& boxes, const glm::dvec3& p, double best) {
  for (const auto& [lo, hi] : boxes) {
    const glm::dvec3 d = p - glm::clamp(p, lo, hi);
    best = std::min(best, glm::dot(d, d));
  }
  return best;
}
}  // namespace

double ViewingRegion::distance2(const glm::dvec3& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : points) best = std::min(best, glm::dot(p - q, p - q));
  return nearest_box2(boxes, p, best);
}

ViewingRegion::Reach ViewingRegion::reach(const glm::dvec3& p, double floor2) const {
  double best = std::numeric_limits<double>::infinity(), sum = 0;
  for (const auto& q : points) {
    const double d2 = glm::dot(p - q, p - q);
    best = std::min(best, d2);
    const double c2 = std::max(d2, floor2);
    sum += 1.0 / (c2 * c2);
  }
  return {std::max(nearest_box2(boxes, p, best), floor2), sum};
}

double ViewingRegion::extent() const {
  Box3 b;
  for (const glm::dvec3& p : points) b.extend(p);
  for (const auto& [lo, hi] : boxes) b.extend(lo), b.extend(hi);
  return b.diagonal();
}

double ViewingRegion::distance(const glm::dvec3& p) const { return std::sqrt(distance2(p)); }

std::ostream& operator<<(std::ostream& os, const ViewingRegion& r) {
  os << "ViewingRegion[" << r.points.size() << (r.points.size() == 1 ? " point" : " points");
  for (const glm::dvec3& p : r.points) os << " " << Xyz{p};
  os << ", " << r.boxes.size() << (r.boxes.size() == 1 ? " box" : " boxes");
  for (const auto& [lo, hi] : r.boxes) {
    Box3 b;
    b.extend(lo), b.extend(hi);
    os << " " << b;
  }
  return os << "]";
}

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
    grid.push_back(n);
  }
}

namespace {
/// Sets bits [from, to) of `words`.
void set_bits(std::uint64_t* words, std::size_t from, std::size_t to) {
  while (from < to) {
    const std::size_t w = from / 64, b = from % 64, n = std::min<std::size_t>(64 - b, to - from);
    words[w] |= (n == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << n) - 1)) << b;
    from += n;
  }
}
}  // namespace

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
      set_bits(words, box_start[b], box_start[b + 1]);
    } else if (!(c - r > na + margin)) {
      // Along a row of the grid only z changes, and each step of the test
      // (n.x x + n.y y, then + n.z z, then < na) is monotone in z, rounding
      // included: the eyes on the near side are a prefix or a suffix of
      // the row, found by bisection with the test itself.
      const std::size_t len = std::size_t(grid[b].z);
      for (std::size_t row = box_start[b]; row < box_start[b + 1]; row += len) {
        const double c_row = n.x * x[row] + n.y * y[row];  // the same for the whole row
        auto near = [&](std::size_t i) { return c_row + n.z * z[i] < na; };
        const std::size_t last = row + len - 1;
        const bool first_near = near(row), last_near = near(last);
        std::size_t lo_i = row, hi_i = last;  // near(lo_i) == first_near, near(hi_i) == last_near
        if (first_near != last_near)
          while (hi_i - lo_i > 1) {
            const std::size_t mid = lo_i + (hi_i - lo_i) / 2;
            (near(mid) == first_near ? lo_i : hi_i) = mid;
          }
        if (first_near)
          set_bits(words, row, first_near == last_near ? last + 1 : hi_i);
        else if (last_near)
          set_bits(words, hi_i, last + 1);
      }
    }
  }
}

}  // namespace meshprep
