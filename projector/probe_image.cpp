#include "projector/probe_image.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>

#include "projector/fast_math.h"

namespace projector {

namespace {
#if defined(__x86_64__)
// Bilinear blend of four half RGB texels with the CPU's half conversion
// (F16C) instead of Imath's 256 KB table. Each load reads 4 halves (a texel
// and the next one's red), so the texel array has one spare half at its end.
__attribute__((target("avx,f16c"))) inline __m128 load_f16c(const Imath::half* t) {
  return _mm_cvtph_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(t)));
}
__attribute__((target("avx,f16c"))) glm::vec3 bilinear_f16c(const Imath::half* t, std::size_t i00, std::size_t i01,
                                                            std::size_t i10, std::size_t i11, float ax, float ay) {
  const __m128 wx1 = _mm_set1_ps(ax), wx0 = _mm_set1_ps(1.0f - ax);
  const __m128 top = _mm_add_ps(_mm_mul_ps(load_f16c(t + i00), wx0), _mm_mul_ps(load_f16c(t + i01), wx1));
  const __m128 bot = _mm_add_ps(_mm_mul_ps(load_f16c(t + i10), wx0), _mm_mul_ps(load_f16c(t + i11), wx1));
  const __m128 c = _mm_add_ps(_mm_mul_ps(top, _mm_set1_ps(1.0f - ay)), _mm_mul_ps(bot, _mm_set1_ps(ay)));
  alignas(16) float out[4];
  _mm_store_ps(out, c);
  return {out[0], out[1], out[2]};
}
const bool kHasF16c = __builtin_cpu_supports("avx") && __builtin_cpu_supports("f16c");
#else
constexpr bool kHasF16c = false;
glm::vec3 bilinear_f16c(const Imath::half*, std::size_t, std::size_t, std::size_t, std::size_t, float, float) {
  return {};
}
#endif

/// x wrapped into [0, n): one step covers every in-range lookup, the modulo
/// (a slow division) only the rest.
inline int wrap(int x, int n) {
  if (x < 0) x += n;
  if (x >= n) x -= n;
  if (x < 0 || x >= n) x = ((x % n) + n) % n;
  return x;
}
}  // namespace

ProbeImage::ProbeImage(const Image& im) : width_(im.width), height_(im.height) {
  texels_.resize(std::size_t(width_) * height_ * 3 + 1);  // + 1: see bilinear_f16c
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
  const int x0 = wrap(static_cast<int>(fx), width_);
  const int x1 = x0 + 1 == width_ ? 0 : x0 + 1;  // wrap across the seam
  const int y0 = std::clamp(static_cast<int>(fy), 0, height_ - 1);
  const int y1 = std::clamp(static_cast<int>(fy) + 1, 0, height_ - 1);  // clamp at the poles
  if (kHasF16c) {
    const std::size_t r0 = std::size_t(y0) * width_, r1 = std::size_t(y1) * width_;
    return bilinear_f16c(texels_.data(), 3 * (r0 + x0), 3 * (r0 + x1), 3 * (r1 + x0), 3 * (r1 + x1), ax, ay);
  }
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
