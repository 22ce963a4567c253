// The point of a triangle closest to a point (Ericson, Real-Time Collision
// Detection, 5.1.5): exact in the triangle's plane, on its edges and at its
// corners, in double.
#pragma once

#include <glm/glm.hpp>

namespace meshprep {

/// The closest point to `p` on triangle (a, b, c); a degenerate triangle
/// gives the closest point of its edges.
inline glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                            const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate: the nearest of the three edges
    auto on_segment = [&](const glm::dvec3& s, const glm::dvec3& e) {
      const glm::dvec3 se = e - s;
      const double l2 = glm::dot(se, se);
      return l2 > 0 ? s + se * glm::clamp(glm::dot(p - s, se) / l2, 0.0, 1.0) : s;
    };
    glm::dvec3 best = on_segment(a, b);
    for (const glm::dvec3& q : {on_segment(b, c), on_segment(c, a)})
      if (glm::dot(q - p, q - p) < glm::dot(best - p, best - p)) best = q;
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + ab * v + ac * w;
}

}  // namespace meshprep
