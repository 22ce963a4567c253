// The CGAL calls of the shells stage (meshprep/retopo/shells.h), in one
// translation unit: CGAL is heavy to compile.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace meshprep::cgal {

/// A triangle soup in a local frame (positions about the cluster's centre).
struct Soup {
  std::vector<glm::dvec3> positions;
  std::vector<glm::uvec3> faces;
};

/// The Boolean union of the closed surfaces `a` and `b` into `out`. False
/// (and `out` untouched) when either is not a closed surface bounding a
/// volume, one intersects itself where they meet, or CGAL refuses the union (its result
/// would be non-manifold).
bool unite(const Soup& a, const Soup& b, Soup& out);

/// CGAL's alpha wrap of `in` (alpha and offset in its units): a closed
/// 2-manifold surface outside `in` by about `offset`.
Soup alpha_wrap(const Soup& in, double alpha, double offset);

}  // namespace meshprep::cgal
