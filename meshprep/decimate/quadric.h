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
  /// The minimiser of q(x) + eps |x - ref|^2, eps = `reg` x the mean of
  /// A's eigenvalues: q's optimum where it is well defined, and the optimum
  /// nearest `ref` where it is not (along a cylinder's axis, across a
  /// plane). The regularised system is never singular, so thin tubes get
  /// the placement that keeps their outline, not an end. False only for an
  /// empty quadric or a non-finite answer.
  bool optimum_near(const glm::dvec3& ref, double reg, glm::dvec3& out) const {
    const double eps = reg * (a2 + b2 + c2) / 3.0;
    if (!(eps > 0)) return false;
    // (A + eps I) d = -(A ref + b), x = ref + d: solved about ref, so far
    // from the origin the correction keeps its digits. By cofactors (one
    // determinant, one division: this runs for every edge of every pass).
    const double A = a2 + eps, B = b2 + eps, C = c2 + eps;
    const double gx = a2 * ref.x + ab * ref.y + ac * ref.z + ad;
    const double gy = ab * ref.x + b2 * ref.y + bc * ref.z + bd;
    const double gz = ac * ref.x + bc * ref.y + c2 * ref.z + cd;
    const double c00 = B * C - bc * bc, c01 = ac * bc - ab * C, c02 = ab * bc - ac * B;
    const double c11 = A * C - ac * ac, c12 = ab * ac - A * bc, c22 = A * B - ab * ab;
    const double det = A * c00 + ab * c01 + ac * c02;
    if (!(std::abs(det) > 0)) return false;
    const double inv = -1.0 / det;
    out = ref +
          glm::dvec3(c00 * gx + c01 * gy + c02 * gz, c01 * gx + c11 * gy + c12 * gz, c02 * gx + c12 * gy + c22 * gz) *
              inv;
    return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
  }
};

}  // namespace meshprep
