// Cube-map convention: six square faces in the order +X, -X, +Y, -Y, +Z, -Z
// (OpenGL's), stored side by side in one (6*res) x res image, row 0 at the
// top of each face. Face (s, t) in [0, 1]^2 maps to the direction of the
// OpenGL table; the face texel weight is (1 + u^2 + v^2)^(-3/2) for
// u, v in [-1, 1] (NOTES.md).
#pragma once

#include <glm/glm.hpp>

namespace projector {

/// Face and continuous face coordinates (s, t in [0, 1]) of a direction.
struct CubeCoord {
  int face;
  double s, t;
};

CubeCoord cube_coords(const glm::dvec3& dir);
/// Unit direction through face coordinates (s, t).
glm::dvec3 cube_direction(int face, double s, double t);
/// Solid angle of texel (i, j) of a res x res face, in steradians (the
/// 6 * res^2 texels sum to 4*pi).
double cube_texel_solid_angle(int i, int j, int res);

}  // namespace projector
