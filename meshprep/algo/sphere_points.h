// Directions spread evenly over the unit sphere, for probing a point's
// surroundings with rays.
#pragma once

#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "meshprep/algo/constants.h"

namespace meshprep {

/// `n` unit vectors on the Fibonacci (golden-angle) spiral: each covers
/// 4 pi / n sr to within a few percent; deterministic. Empty for n <= 0.
inline std::vector<glm::dvec3> fibonacci_sphere(int n) {
  std::vector<glm::dvec3> d;
  if (n <= 0) return d;
  d.reserve(static_cast<std::size_t>(n));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

}  // namespace meshprep
