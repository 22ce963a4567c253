#include "projector/render/probe_image.h"

#if defined(__x86_64__)
#include <cpuid.h>
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <string>

#include "projector/render/fast_math.h"

namespace projector {

namespace {
#if defined(__x86_64__)
// Texel blends with the CPU's half conversion (F16C) instead of Imath's
// 256 KB table. Each load reads 4 halves (a texel and the next one's red),
// hence the spare half at the end of every level.
__attribute__((target("avx,f16c"))) inline __m128 load_f16c(const Imath::half* t) {
  return _mm_cvtph_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(t)));
}
__attribute__((target("avx,f16c"))) glm::vec3 blend_f16c(const Imath::half* t, const std::size_t* idx, const float* w,
                                                         int n) {
  __m128 c = _mm_setzero_ps();
  for (int i = 0; i < n; ++i) c = _mm_add_ps(c, _mm_mul_ps(load_f16c(t + idx[i]), _mm_set1_ps(w[i])));
  alignas(16) float out[4];
  _mm_store_ps(out, c);
  return {out[0], out[1], out[2]};
}
// Catmull-Rom over four rows of four texels that do not cross the seam:
// each row is 12 contiguous halves, two loads (8 + 4 halves), weighted by
// vectors that repeat each texel's weight over its three channels; the
// channels are gathered once at the end.
__attribute__((target("avx,f16c"))) glm::vec3 bicubic_rows_f16c(const Imath::half* const rows[4], const float* wx,
                                                                const float* wy) {
  const __m256 a = _mm256_setr_ps(wx[0], wx[0], wx[0], wx[1], wx[1], wx[1], wx[2], wx[2]);
  const __m128 b = _mm_setr_ps(wx[2], wx[3], wx[3], wx[3]);
  __m256 acc8 = _mm256_setzero_ps();
  __m128 acc4 = _mm_setzero_ps();
  for (int j = 0; j < 4; ++j) {
    const __m256 lo = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[j])));
    const __m128 hi = _mm_cvtph_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(rows[j] + 8)));
    acc8 = _mm256_add_ps(acc8, _mm256_mul_ps(lo, _mm256_mul_ps(a, _mm256_set1_ps(wy[j]))));
    acc4 = _mm_add_ps(acc4, _mm_mul_ps(hi, _mm_mul_ps(b, _mm_set1_ps(wy[j]))));
  }
  alignas(32) float p[8];
  alignas(16) float q[4];
  _mm256_store_ps(p, acc8);
  _mm_store_ps(q, acc4);
  // p: R0 G0 B0 R1 G1 B1 R2 G2, q: B2 R3 G3 B3.
  return {p[0] + p[3] + p[6] + q[1], p[1] + p[4] + p[7] + q[2], p[2] + p[5] + q[0] + q[3]};
}
/// F16C from CPUID (leaf 1, ECX): clang's __builtin_cpu_supports knows no
/// "f16c" (the fuzz build is clang's); "avx" also checks the OS saves YMM.
bool cpu_has_f16c() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  return __get_cpuid(1, &a, &b, &c, &d) && (c & bit_F16C) != 0;
}
const bool kHasF16c = __builtin_cpu_supports("avx") && cpu_has_f16c();
#else
constexpr bool kHasF16c = false;
glm::vec3 blend_f16c(const Imath::half*, const std::size_t*, const float*, int) { return {}; }
glm::vec3 bicubic_rows_f16c(const Imath::half* const*, const float*, const float*) { return {}; }
#endif

/// sum w[i] x texel at half offset idx[i].
glm::vec3 blend(const Imath::half* t, const std::size_t* idx, const float* w, int n) {
  if (kHasF16c) return blend_f16c(t, idx, w, n);
  glm::vec3 c(0.0f);
  for (int i = 0; i < n; ++i) c += w[i] * glm::vec3(float(t[idx[i]]), float(t[idx[i] + 1]), float(t[idx[i] + 2]));
  return c;
}

/// x wrapped into [0, n): one step covers every in-range lookup, the modulo
/// (a slow division) only the rest.
inline int wrap(int x, int n) {
  if (x < 0) x += n;
  if (x >= n) x -= n;
  if (x < 0 || x >= n) x = ((x % n) + n) % n;
  return x;
}
}  // namespace


ProbeImage::ProbeImage(const Image& im) {
  Level base{im.width, im.height, std::vector<Imath::half>(std::size_t(im.width) * im.height * 3 + 1)};
  // The pyramid is boxed from floats (a box of halves would round each level).
  std::vector<float> prev(std::size_t(im.width) * im.height * 3);
  for (std::size_t i = 0, n = std::size_t(im.width) * im.height; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      base.texels[3 * i + c] = Imath::half(im.pixels[i * im.channels + std::min(c, im.channels - 1)]);
      prev[3 * i + c] = float(base.texels[3 * i + c]);
    }
  levels_.push_back(std::move(base));
  int w = im.width, h = im.height;
  while (w % 2 == 0 && h % 2 == 0 && w > 2) {
    const int nw = w / 2, nh = h / 2;
    std::vector<float> cur(std::size_t(nw) * nh * 3);
    for (int y = 0; y < nh; ++y) {
      const float* r0 = &prev[std::size_t(2 * y) * w * 3];
      const float* r1 = r0 + std::size_t(w) * 3;
      for (int x = 0; x < nw; ++x)
        for (int c = 0; c < 3; ++c)
          cur[(std::size_t(y) * nw + x) * 3 + c] =
              0.25f * (r0[6 * x + c] + r0[6 * x + 3 + c] + r1[6 * x + c] + r1[6 * x + 3 + c]);
    }
    Level l{nw, nh, std::vector<Imath::half>(cur.size() + 1)};
    for (std::size_t i = 0; i < cur.size(); ++i) l.texels[i] = Imath::half(cur[i]);
    levels_.push_back(std::move(l));
    prev.swap(cur);
    w = nw, h = nh;
  }
}

std::size_t ProbeImage::bytes() const {
  std::size_t b = 0;
  for (const Level& l : levels_) b += l.texels.size() * sizeof(Imath::half);
  return b;
}

glm::vec2 ProbeImage::uv(const glm::vec3& d) const { return fast_latlong_uv(d); }

glm::vec3 ProbeImage::sample(const glm::vec3& dir) const { return sample_uv(fast_latlong_uv(dir)); }

glm::vec3 ProbeImage::bilinear(int level, const glm::vec2& t) const {
  const Level& l = levels_[level];
  const int w = l.width, h = l.height;
  // Texel centres sit at half-integers: interpolate between the two around.
  const float x = t.x * w - 0.5f, y = t.y * h - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  const int x0 = wrap(static_cast<int>(fx), w);
  const int x1 = x0 + 1 == w ? 0 : x0 + 1;  // wrap across the seam
  const int y0 = std::clamp(static_cast<int>(fy), 0, h - 1);
  const int y1 = std::clamp(static_cast<int>(fy) + 1, 0, h - 1);  // clamp at the poles
  const std::size_t r0 = std::size_t(y0) * w, r1 = std::size_t(y1) * w;
  const std::size_t idx[4] = {3 * (r0 + x0), 3 * (r0 + x1), 3 * (r1 + x0), 3 * (r1 + x1)};
  const float wt[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  return blend(l.texels.data(), idx, wt, 4);
}

glm::vec3 ProbeImage::sample_uv_lod(const glm::vec2& uv, float lod) const {
  if (!(lod > 0.0f) || levels_.size() == 1) return bilinear(0, uv);
  const int last = static_cast<int>(levels_.size()) - 1;
  lod = std::min(lod, float(last));
  const int l0 = static_cast<int>(lod);
  const float f = lod - l0;
  const glm::vec3 a = bilinear(l0, uv);
  return f > 0.0f && l0 < last ? a * (1.0f - f) + bilinear(l0 + 1, uv) * f : a;
}

glm::vec3 ProbeImage::sample_bicubic_uv(const glm::vec2& t) const {
  const Level& l = levels_[0];
  const int w = l.width, h = l.height;
  const float x = t.x * w - 0.5f, y = t.y * h - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  // Catmull-Rom weights of the four texels about the sample, each axis.
  auto weights = [](float a, float* wt) {
    const float a2 = a * a, a3 = a2 * a;
    wt[0] = 0.5f * (-a3 + 2 * a2 - a);
    wt[1] = 0.5f * (3 * a3 - 5 * a2 + 2);
    wt[2] = 0.5f * (-3 * a3 + 4 * a2 + a);
    wt[3] = 0.5f * (a3 - a2);
  };
  float wx[4], wy[4];
  weights(x - fx, wx);
  weights(y - fy, wy);
  const int x0 = static_cast<int>(fx) - 1, y0 = static_cast<int>(fy) - 1;
  if (kHasF16c && x0 >= 0 && x0 + 4 <= w) {  // each row's 12 halves are contiguous
    const Imath::half* rows[4];
    for (int j = 0; j < 4; ++j) rows[j] = &l.texels[3 * (std::size_t(std::clamp(y0 + j, 0, h - 1)) * w + x0)];
    return glm::max(bicubic_rows_f16c(rows, wx, wy), glm::vec3(0.0f));
  }
  std::size_t idx[16];
  float wt[16];
  for (int j = 0; j < 4; ++j) {
    const std::size_t row = std::size_t(std::clamp(y0 + j, 0, h - 1)) * w;
    for (int i = 0; i < 4; ++i) {
      idx[4 * j + i] = 3 * (row + wrap(x0 + i, w));  // across the seam
      wt[4 * j + i] = wx[i] * wy[j];
    }
  }
  return glm::max(blend(l.texels.data(), idx, wt, 16), glm::vec3(0.0f));
}

glm::vec3 ProbeImage::sample_nearest(const glm::vec3& dir) const {
  const Level& l = levels_[0];
  const glm::vec2 t = uv(dir);
  const int x = wrap(static_cast<int>(t.x * l.width), l.width);
  const int y = std::clamp(static_cast<int>(t.y * l.height), 0, l.height - 1);
  const std::size_t idx = 3 * (std::size_t(y) * l.width + x);
  return {float(l.texels[idx]), float(l.texels[idx + 1]), float(l.texels[idx + 2])};
}

}  // namespace projector
