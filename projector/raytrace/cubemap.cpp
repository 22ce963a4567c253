#include "projector/raytrace/cubemap.h"

#include <cmath>

namespace projector {

CubeCoord cube_coords(const glm::dvec3& d) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int face;
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = d.x >= 0 ? 0 : 1;
    ma = ax;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
  } else if (ay >= az) {
    face = d.y >= 0 ? 2 : 3;
    ma = ay;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
  } else {
    face = d.z >= 0 ? 4 : 5;
    ma = az;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
  }
  if (!(ma > 0)) return {4, 0.5, 0.5};
  return {face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}

glm::dvec3 cube_direction(int face, double s, double t) {
  const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
  glm::dvec3 d;
  switch (face) {
    case 0:
      d = {1.0, -tc, -sc};
      break;
    case 1:
      d = {-1.0, -tc, sc};
      break;
    case 2:
      d = {sc, 1.0, tc};
      break;
    case 3:
      d = {sc, -1.0, -tc};
      break;
    case 4:
      d = {sc, -tc, 1.0};
      break;
    default:
      d = {-sc, -tc, -1.0};
      break;
  }
  return glm::normalize(d);
}

double cube_texel_solid_angle(int i, int j, int res) {
  // Exact: the solid angle of [x0,x1]x[y0,y1] on the plane at distance 1 is
  // F(x1,y1) - F(x0,y1) - F(x1,y0) + F(x0,y0), F = atan(x y / sqrt(x^2+y^2+1)).
  auto F = [](double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); };
  const double x0 = 2.0 * i / res - 1.0, x1 = 2.0 * (i + 1) / res - 1.0;
  const double y0 = 2.0 * j / res - 1.0, y1 = 2.0 * (j + 1) / res - 1.0;
  return F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0);
}

}  // namespace projector
