// The equirectangular (lat-long) convention of CONTRACT.md, in one place.
//
// Pixel (i, j) of a W x H image (W = 2H) has its centre at
//   lon = 2*pi*(i + 0.5)/W - pi,   lat = pi/2 - pi*(j + 0.5)/H
// and looks along d = (cos(lat) sin(lon), sin(lat), -cos(lat) cos(lon)):
// the centre looks down -Z, row 0 is straight up, the seam is at +Z.
// Continuous image coordinates (x, y) put pixel (i, j) over [i, i+1) x [j, j+1).
#pragma once

#include <glm/glm.hpp>

namespace projector {

/// Direction through continuous image coordinates (x, y); pixel centres are
/// at (i + 0.5, j + 0.5). Unit length.
glm::dvec3 latlong_direction(double x, double y, int width, int height);

/// Continuous image coordinates of a direction (need not be unit): x wraps
/// into [0, width), y is clamped into [0, height]. Stable at the poles
/// (atan2 on both angles) and at the seam.
glm::dvec2 latlong_coords(const glm::dvec3& dir, int width, int height);

/// WS-PSNR row weight cos((j + 0.5 - H/2) * pi / H) (JVET 360Lib).
double latlong_row_weight(int j, int height);

/// Exact solid angle of one pixel in row j, in steradians; the sum over the
/// image is 4*pi.
double latlong_pixel_solid_angle(int j, int width, int height);

}  // namespace projector
