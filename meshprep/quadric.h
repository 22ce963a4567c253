// Garland-Heckbert error quadric: the sum of weighted squared distances to
// planes, as a symmetric 4x4 matrix (10 coefficients), plus the area of the
// faces it came from (so that an error can be read as an RMS over area).
#pragma once

#include <cmath>

#include <glm/glm.hpp>

namespace meshprep {

struct Quadric {
  double a2 = 0, ab = 0, ac = 0, ad = 0, b2 = 0, bc = 0, bd = 0, c2 = 0, cd = 0, d2 = 0, area = 0;

  /// w x (n . p + d)^2, for a unit normal n.
  static Quadric plane(const glm::dvec3& n, double d, double w) {
    Quadric q;
    q.a2 = w * n.x * n.x, q.ab = w * n.x * n.y, q.ac = w * n.x * n.z, q.ad = w * n.x * d;
    q.b2 = w * n.y * n.y, q.bc = w * n.y * n.z, q.bd = w * n.y * d;
    q.c2 = w * n.z * n.z, q.cd = w * n.z * d, q.d2 = w * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a2 += o.a2, ab += o.ab, ac += o.ac, ad += o.ad, b2 += o.b2, bc += o.bc, bd += o.bd, c2 += o.c2, cd += o.cd,
        d2 += o.d2, area += o.area;
    return *this;
  }
  double eval(const glm::dvec3& p) const {
    const double x = p.x, y = p.y, z = p.z;
    return a2 * x * x + 2 * ab * x * y + 2 * ac * x * z + 2 * ad * x + b2 * y * y + 2 * bc * y * z + 2 * bd * y +
           c2 * z * z + 2 * cd * z + d2;
  }
  /// The minimiser, when the system is well conditioned (false otherwise).
  bool optimum(glm::dvec3& out) const {
    // A x = -(ad, bd, cd) with A symmetric, by its cofactors (one determinant,
    // one division: this runs for every edge of every pass).
    const double c00 = b2 * c2 - bc * bc, c01 = ac * bc - ab * c2, c02 = ab * bc - ac * b2;
    const double c11 = a2 * c2 - ac * ac, c12 = ab * ac - a2 * bc, c22 = a2 * b2 - ab * ab;
    const double det = a2 * c00 + ab * c01 + ac * c02;
    const double scale = std::abs(a2 * b2 * c2) + 1e-300;
    if (std::abs(det) < 1e-9 * scale) return false;
    const double inv = -1.0 / det;
    out = glm::dvec3(c00 * ad + c01 * bd + c02 * cd, c01 * ad + c11 * bd + c12 * cd, c02 * ad + c12 * bd + c22 * cd) *
          inv;
    return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
  }
};

}  // namespace meshprep
