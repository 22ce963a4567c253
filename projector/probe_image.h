// A probe's 360 colour image held once, compactly: half-float RGB, 6 bytes a
// texel (an 8192 x 4096 probe is 201 MB; nine are 1.8 GB). Bilinear lookups
// wrap in longitude and clamp in latitude, so there is no crack at the seam
// or the poles.
#pragma once

#include <Imath/half.h>

#include <vector>

#include <glm/glm.hpp>

#include "projector/image.h"

namespace projector {

class ProbeImage {
 public:
  ProbeImage() = default;
  /// From a linear RGB(A) lat-long image (W = 2H).
  explicit ProbeImage(const Image& im);

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return texels_.empty(); }
  std::size_t bytes() const { return texels_.size() * sizeof(Imath::half); }

  /// Bilinear colour along unit direction `dir`.
  glm::vec3 sample(const glm::vec3& dir) const;
  /// Bilinear colour at lat-long coordinates `uv` in [0, 1]^2 (see uv()).
  glm::vec3 sample_uv(const glm::vec2& uv) const;
  /// Colour of the texel `dir` falls in (the naive lookup, for comparison).
  glm::vec3 sample_nearest(const glm::vec3& dir) const;
  /// Continuous lat-long coordinates of `dir` in [0,1]^2 (u right, v down).
  glm::vec2 uv(const glm::vec3& dir) const;

 private:
  glm::vec3 texel(int x, int y) const {
    const Imath::half* t = &texels_[(std::size_t(y) * width_ + x) * 3];
    return {float(t[0]), float(t[1]), float(t[2])};
  }
  int width_ = 0, height_ = 0;
  std::vector<Imath::half> texels_;
};

}  // namespace projector
