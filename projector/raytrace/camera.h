// Cameras for the renderer: 360 (equirectangular, CONTRACT.md convention)
// from a point, or pinhole; either as a stereo pair (over-under: left eye on
// top) with an inter-pupillary distance.
#pragma once

#include <iosfwd>

#include <glm/glm.hpp>

namespace projector {

struct Camera {
  enum class Type { Equirect, Pinhole };
  Type type = Type::Equirect;
  glm::dvec3 position{0.0};
  int width = 2048;        ///< equirect: height is width / 2
  int height = 0;          ///< pinhole only (0: width * 9 / 16)
  double yaw_deg = 0.0;    ///< pinhole: 0 looks down -Z, +90 looks down +X
  double pitch_deg = 0.0;  ///< pinhole: + looks up
  double vfov_deg = 90.0;  ///< pinhole: vertical field of view
  double ipd = 0.0;        ///< > 0: stereo pair, over-under (left on top)

  int eye_height() const { return type == Type::Equirect ? width / 2 : (height > 0 ? height : width * 9 / 16); }
  int image_height() const { return eye_height() * (ipd > 0 ? 2 : 1); }

  /// Ray through continuous image coordinates (x, y) of the full image
  /// (both eyes): origin and unit direction.
  void ray(double x, double y, glm::dvec3& origin, glm::dvec3& dir) const;
  /// Solid angle of pixel row `j` of one eye (equirect: exact; pinhole: at
  /// the row's centre column), for weighting pixels by the area they see.
  double pixel_solid_angle(int x, int j) const;
};

std::ostream& operator<<(std::ostream& os, const Camera& c);

}  // namespace projector
