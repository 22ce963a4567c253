#include "projector/raytrace/camera.h"

#include <cmath>
#include <ostream>

#include "meshprep/algo/constants.h"
#include "projector/raytrace/latlong.h"

namespace projector {

void Camera::ray(double x, double y, glm::dvec3& origin, glm::dvec3& dir) const {
  const int eh = eye_height();
  int eye = 0;
  if (ipd > 0 && y >= eh) {
    eye = 1;
    y -= eh;
  }
  const double eye_sign = ipd > 0 ? (eye == 0 ? -0.5 : 0.5) : 0.0;
  if (type == Type::Equirect) {
    dir = latlong_direction(x, y, width, eh);
    // Omnidirectional stereo: the eyes sit on a circle, across the view.
    const double lon = 2.0 * meshprep::kPi * x / width - meshprep::kPi;
    origin = position + eye_sign * ipd * glm::dvec3(std::cos(lon), 0.0, std::sin(lon));
    return;
  }
  const double yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
  const glm::dvec3 fwd(std::sin(yaw) * std::cos(pitch), std::sin(pitch), -std::cos(yaw) * std::cos(pitch));
  const glm::dvec3 right = glm::normalize(glm::cross(fwd, glm::dvec3(0, 1, 0)));
  const glm::dvec3 up = glm::cross(right, fwd);
  const double th = std::tan(glm::radians(vfov_deg) * 0.5), aspect = double(width) / eh;
  const double sx = (2.0 * x / width - 1.0) * th * aspect, sy = (1.0 - 2.0 * y / eh) * th;
  dir = glm::normalize(fwd + sx * right + sy * up);
  origin = position + eye_sign * ipd * right;
}

double Camera::pixel_solid_angle(int x, int j) const {
  const int eh = eye_height();
  j %= eh;
  if (type == Type::Equirect) return latlong_pixel_solid_angle(j, width, eh);
  // Pinhole: the pixel's area on the image plane at distance 1, over r^3.
  const double th = std::tan(glm::radians(vfov_deg) * 0.5), aspect = double(width) / eh;
  const double px = 2.0 * th * aspect / width, py = 2.0 * th / eh;
  const double sx = (2.0 * (x + 0.5) / width - 1.0) * th * aspect, sy = (1.0 - 2.0 * (j + 0.5) / eh) * th;
  const double r2 = 1.0 + sx * sx + sy * sy;
  return px * py / (r2 * std::sqrt(r2));
}

std::ostream& operator<<(std::ostream& os, const Camera& c) {
  os << "Camera[" << (c.type == Camera::Type::Equirect ? "equirect" : "pinhole") << " at (" << c.position.x << ", "
     << c.position.y << ", " << c.position.z << ") " << c.width << "x" << c.image_height();
  if (c.ipd > 0) os << " stereo ipd " << c.ipd;
  return os << "]";
}

}  // namespace projector
