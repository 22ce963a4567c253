#include "projector/probe_image.h"

#include "projector/fast_math.h"

#include <algorithm>
#include <cmath>

namespace projector {

ProbeImage::ProbeImage(const Image& im) : width_(im.width), height_(im.height) {
  texels_.resize(std::size_t(width_) * height_ * 3);
  for (std::size_t i = 0, n = std::size_t(width_) * height_; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      texels_[3 * i + c] = Imath::half(im.pixels[i * im.channels + std::min(c, im.channels - 1)]);
}

glm::vec2 ProbeImage::uv(const glm::vec3& d) const { return fast_latlong_uv(d); }

glm::vec3 ProbeImage::sample(const glm::vec3& dir) const { return sample_uv(fast_latlong_uv(dir)); }

glm::vec3 ProbeImage::sample_uv(const glm::vec2& t) const {
  // Texel centres sit at half-integers: interpolate between the two around.
  const float x = t.x * width_ - 0.5f, y = t.y * height_ - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  int x0 = static_cast<int>(fx) % width_;
  if (x0 < 0) x0 += width_;
  const int x1 = x0 + 1 == width_ ? 0 : x0 + 1;  // wrap across the seam
  const int y0 = std::clamp(static_cast<int>(fy), 0, height_ - 1);
  const int y1 = std::clamp(static_cast<int>(fy) + 1, 0, height_ - 1);  // clamp at the poles
  return (texel(x0, y0) * (1 - ax) + texel(x1, y0) * ax) * (1 - ay) +
         (texel(x0, y1) * (1 - ax) + texel(x1, y1) * ax) * ay;
}

glm::vec3 ProbeImage::sample_nearest(const glm::vec3& dir) const {
  const glm::vec2 t = uv(dir);
  int x = static_cast<int>(t.x * width_), y = static_cast<int>(t.y * height_);
  x = x >= width_ ? x - width_ : x;
  return texel(std::clamp(x, 0, width_ - 1), std::clamp(y, 0, height_ - 1));
}

}  // namespace projector
