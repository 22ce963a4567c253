#include "projector/evaluate/image_metrics.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "projector/raytrace/latlong.h"

namespace projector {

namespace {
void require_same_size(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
}
float clamp01(float v) { return std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f); }
float channel(const Image& im, int x, int y, int c) { return clamp01(im.at(x, y)[std::min(c, im.channels - 1)]); }
bool in_mask(const std::vector<char>& m, std::size_t i) { return m.empty() || m[i]; }
}  // namespace

std::vector<char> coverage_mask(const Image& im) {
  std::vector<char> m(std::size_t(im.width) * im.height, 1);
  if (im.channels < 4) return m;
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = im.pixels[i * im.channels + 3] > 0.0f;
  return m;
}

double ws_psnr(const Image& a, const Image& b, const std::vector<char>& mask) {
  require_same_size(a, b);
  double se = 0, wsum = 0;
  for (int y = 0; y < a.height; ++y) {
    const double w = latlong_row_weight(y, a.height);
    for (int x = 0; x < a.width; ++x) {
      if (!in_mask(mask, std::size_t(y) * a.width + x)) continue;
      for (int c = 0; c < 3; ++c) {
        const double e = double(channel(a, x, y, c)) - channel(b, x, y, c);
        se += w * e * e;
      }
      wsum += 3 * w;
    }
  }
  if (wsum <= 0) return std::numeric_limits<double>::quiet_NaN();
  return se > 0 ? 10.0 * std::log10(wsum / se) : std::numeric_limits<double>::infinity();
}

SsimResult ssim(const Image& a, const Image& b, const std::vector<char>& mask) {
  require_same_size(a, b);
  const int W = a.width, H = a.height;
  auto luma = [&](const Image& im) {
    std::vector<float> l(std::size_t(W) * H);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        l[std::size_t(y) * W + x] = 0.2126f * linear_to_srgb(channel(im, x, y, 0)) +
                                    0.7152f * linear_to_srgb(channel(im, x, y, 1)) +
                                    0.0722f * linear_to_srgb(channel(im, x, y, 2));
    return l;
  };
  const std::vector<float> la = luma(a), lb = luma(b);
  // Moments in double: variances are differences of nearly equal numbers.
  double g[11];
  double gs = 0;
  for (int i = 0; i < 11; ++i) gs += g[i] = std::exp(-0.5 * (i - 5) * (i - 5) / (1.5 * 1.5));
  for (double& v : g) v /= gs;
  // Separable Gaussian of the five moments: horizontal (wrapping), vertical (clamped).
  const std::size_t n = std::size_t(W) * H;
  std::vector<double> src[5], tmp[5], out[5];
  for (int m = 0; m < 5; ++m) src[m].resize(n), tmp[m].resize(n), out[m].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a_ = la[i], b_ = lb[i];
    src[0][i] = a_, src[1][i] = b_, src[2][i] = a_ * a_, src[3][i] = b_ * b_, src[4][i] = a_ * b_;
  }
  tbb::parallel_for(0, 5, [&](int m) {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        double s = 0;
        for (int k = -5; k <= 5; ++k) s += g[k + 5] * src[m][std::size_t(y) * W + ((x + k) % W + W) % W];
        tmp[m][std::size_t(y) * W + x] = s;
      }
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        double s = 0;
        for (int k = -5; k <= 5; ++k) s += g[k + 5] * tmp[m][std::size_t(std::clamp(y + k, 0, H - 1)) * W + x];
        out[m][std::size_t(y) * W + x] = s;
      }
  });
  const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  SsimResult r;
  r.map = Image(W, H, 1);
  double sum = 0, wsum = 0;
  for (int y = 0; y < H; ++y) {
    const double w = latlong_row_weight(y, H);
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      const double mu_a = out[0][i], mu_b = out[1][i];
      const double va = std::max(0.0, out[2][i] - mu_a * mu_a), vb = std::max(0.0, out[3][i] - mu_b * mu_b);
      const double cov = out[4][i] - mu_a * mu_b;
      const double s = ((2 * mu_a * mu_b + C1) * (2 * cov + C2)) / ((mu_a * mu_a + mu_b * mu_b + C1) * (va + vb + C2));
      r.map.pixels[i] = static_cast<float>(s);
      if (!in_mask(mask, i)) continue;
      sum += w * s;
      wsum += w;
    }
  }
  r.mean = wsum > 0 ? sum / wsum : std::numeric_limits<double>::quiet_NaN();
  return r;
}

Image abs_error(const Image& a, const Image& b) {
  require_same_size(a, b);
  Image e(a.width, a.height, 1);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      float s = 0;
      for (int c = 0; c < 3; ++c) s += std::abs(channel(a, x, y, c) - channel(b, x, y, c));
      e.at(x, y)[0] = s / 3.0f;
    }
  return e;
}

Image heatmap(const Image& v, float lo, float hi, const std::vector<char>& mask) {
  Image out(v.width, v.height, 3);
  const glm::vec3 c0(0.05f, 0.0f, 0.25f), c1(0.13f, 0.57f, 0.55f), c2(0.99f, 0.91f, 0.14f);
  for (std::size_t i = 0, n = std::size_t(v.width) * v.height; i < n; ++i) {
    if (!in_mask(mask, i)) continue;
    const float t = std::clamp((v.pixels[i * v.channels] - lo) / std::max(hi - lo, 1e-12f), 0.0f, 1.0f);
    const glm::vec3 c = t < 0.5f ? glm::mix(c0, c1, t * 2) : glm::mix(c1, c2, t * 2 - 1);
    out.pixels[3 * i] = c.x, out.pixels[3 * i + 1] = c.y, out.pixels[3 * i + 2] = c.z;
  }
  return out;
}

}  // namespace projector
