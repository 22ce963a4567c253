// Float approximations for the renderer's per-pixel work, with their error
// bounds (checked in tests/render/probe_image_test.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <glm/glm.hpp>

#include "meshprep/algo/constants.h"

namespace projector {

using meshprep::kPiF;

/// atan2 to about 1e-5 rad (a degree-11 odd minimax polynomial on [0, 1]).
inline float fast_atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  // Branch-free (selects), so that loops over it vectorise; 0 / 0 at the
  // origin is selected away.
  const float a = mx > 0.0f ? mn / mx : 0.0f, s = a * a;
  float r = a * (0.99997726f +
                 s * (-0.33262347f + s * (0.19354346f + s * (-0.11643287f + s * (0.05265332f + s * -0.01172120f)))));
  r = ay > ax ? 0.5f * kPiF - r : r;
  r = x < 0 ? kPiF - r : r;
  return y < 0 ? -r : r;
}

/// acos to 7e-5 rad (Abramowitz & Stegun 4.4.45).
inline float fast_acos(float x) {
  x = std::min(std::max(x, -1.0f), 1.0f);  // not fmin: it is a call, and stops vectorisation
  const float ax = std::abs(x);
  const float r = std::sqrt(1.0f - ax) * (1.5707288f + ax * (-0.2121144f + ax * (0.0742610f - 0.0187293f * ax)));
  return x >= 0 ? r : kPiF - r;
}

/// Natural log to about 1e-4 absolute for normal positive floats.
inline float fast_log(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const int e = static_cast<int>((bits >> 23) & 255) - 127;
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;  // mantissa in [1, 2)
  float m;
  std::memcpy(&m, &bits, 4);
  // log(m) on [1, 2): a polynomial in t = m - 1.
  const float t = m - 1.0f;
  const float lm = t * (0.99949556f + t * (-0.49190896f + t * (0.28947478f + t * (-0.13606275f + t * 0.03215845f))));
  return lm + 0.69314718f * e;
}

/// Lat-long coordinates of a direction in [0, 1]^2 (u from the left edge,
/// v from the top), CONTRACT.md's convention, with fast_atan2.
inline glm::vec2 fast_latlong_uv(const glm::vec3& d) {
  const float lon = fast_atan2(d.x, -d.z), lat = fast_atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z));
  float u = (lon + kPiF) * (0.5f / kPiF);
  u = u >= 1.0f ? u - 1.0f : u;
  return {u, (0.5f * kPiF - lat) * (1.0f / kPiF)};
}

}  // namespace projector
