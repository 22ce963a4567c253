#include "projector/raytrace/latlong.h"

#include <cmath>

#include "meshprep/algo/constants.h"

namespace projector {

namespace {
using meshprep::kPi;
}

glm::dvec3 latlong_direction(double x, double y, int width, int height) {
  const double lon = 2.0 * kPi * x / width - kPi;
  const double lat = 0.5 * kPi - kPi * y / height;
  const double c = std::cos(lat);
  return {c * std::sin(lon), std::sin(lat), -c * std::cos(lon)};
}

glm::dvec2 latlong_coords(const glm::dvec3& d, int width, int height) {
  const double lon = std::atan2(d.x, -d.z);  // in [-pi, pi]
  const double lat = std::atan2(d.y, std::hypot(d.x, d.z));
  double x = (lon + kPi) / (2.0 * kPi) * width;
  if (x >= width) x -= width;
  if (x < 0) x += width;
  if (x >= width) x = 0;  // x was -tiny: rounding brought it back to width
  double y = (0.5 * kPi - lat) / kPi * height;
  y = std::fmin(std::fmax(y, 0.0), static_cast<double>(height));
  return {x, y};
}

double latlong_row_weight(int j, int height) { return std::cos((j + 0.5 - 0.5 * height) * kPi / height); }

double latlong_pixel_solid_angle(int j, int width, int height) {
  const double lat_top = 0.5 * kPi - kPi * j / height;
  const double lat_bottom = 0.5 * kPi - kPi * (j + 1) / height;
  return (2.0 * kPi / width) * (std::sin(lat_top) - std::sin(lat_bottom));
}

}  // namespace projector
