#include "projector/evaluate/flip.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "meshprep/algo/constants.h"
#include "projector/raytrace/latlong.h"

namespace projector {

namespace {

using meshprep::kPi;
using V3 = std::array<float, 3>;

// sRGB (D65) <-> XYZ, the reference white, and the CIELAB and YCxCz forms.
constexpr float kWhite[3] = {0.950428545f, 1.0f, 1.088900371f};

V3 lin_to_xyz(const V3& c) {
  return {0.4124564f * c[0] + 0.3575761f * c[1] + 0.1804375f * c[2],
          0.2126729f * c[0] + 0.7151522f * c[1] + 0.0721750f * c[2],
          0.0193339f * c[0] + 0.1191920f * c[1] + 0.9503041f * c[2]};
}
V3 xyz_to_lin(const V3& c) {
  return {3.2404542f * c[0] - 1.5371385f * c[1] - 0.4985314f * c[2],
          -0.9692660f * c[0] + 1.8760108f * c[1] + 0.0415560f * c[2],
          0.0556434f * c[0] - 0.2040259f * c[1] + 1.0572252f * c[2]};
}
V3 xyz_to_ycxcz(const V3& c) {
  const float x = c[0] / kWhite[0], y = c[1] / kWhite[1], z = c[2] / kWhite[2];
  return {116.0f * y - 16.0f, 500.0f * (x - y), 200.0f * (y - z)};
}
V3 ycxcz_to_xyz(const V3& c) {
  const float y = (c[0] + 16.0f) / 116.0f, x = y + c[1] / 500.0f, z = y - c[2] / 200.0f;
  return {x * kWhite[0], y * kWhite[1], z * kWhite[2]};
}
V3 xyz_to_lab(const V3& c) {
  const float d = 6.0f / 29.0f;
  auto f = [d](float t) { return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0f / 29.0f; };
  const float fx = f(c[0] / kWhite[0]), fy = f(c[1] / kWhite[1]), fz = f(c[2] / kWhite[2]);
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}
V3 hunt(const V3& lab) { return {lab[0], 0.01f * lab[0] * lab[1], 0.01f * lab[0] * lab[2]}; }
float hyab(const V3& a, const V3& b) {
  return std::abs(a[0] - b[0]) + std::sqrt((a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/// A square kernel of radius r.
struct Kernel {
  int r = 0;
  std::vector<float> w;  ///< (2r+1)^2, row-major
  float at(int dx, int dy) const { return w[std::size_t(dy + r) * (2 * r + 1) + (dx + r)]; }
};

/// Contrast sensitivity as a sum of two Gaussians (the paper's Table 1).
Kernel csf_kernel(double ppd, double a1, double b1, double a2, double b2) {
  Kernel k;
  const double max_b = 0.04;  // the largest of all six scale parameters
  k.r = static_cast<int>(std::ceil(3.0 * std::sqrt(max_b / (2 * kPi * kPi)) * ppd));
  const int n = 2 * k.r + 1;
  k.w.resize(std::size_t(n) * n);
  double sum = 0;
  for (int y = -k.r; y <= k.r; ++y)
    for (int x = -k.r; x <= k.r; ++x) {
      const double z = (x * x + y * y) / (ppd * ppd);
      const double v = a1 * std::sqrt(kPi / b1) * std::exp(-kPi * kPi * z / b1) +
                       a2 * std::sqrt(kPi / b2) * std::exp(-kPi * kPi * z / b2);
      k.w[std::size_t(y + k.r) * n + (x + k.r)] = static_cast<float>(v);
      sum += v;
    }
  for (float& v : k.w) v = static_cast<float>(v / sum);
  return k;
}

/// First (edge) or second (point) Gaussian derivative along x, positive
/// weights summing to 1 and negative ones to -1.
Kernel feature_kernel(double ppd, bool point) {
  const double sd = 0.5 * 0.082 * ppd;
  Kernel k;
  k.r = static_cast<int>(std::ceil(3 * sd));
  const int n = 2 * k.r + 1;
  k.w.resize(std::size_t(n) * n);
  double pos = 0, neg = 0;
  for (int y = -k.r; y <= k.r; ++y)
    for (int x = -k.r; x <= k.r; ++x) {
      const double g = std::exp(-(x * x + y * y) / (2 * sd * sd));
      const double v = point ? (x * x / (sd * sd) - 1) * g : -x * g;
      k.w[std::size_t(y + k.r) * n + (x + k.r)] = static_cast<float>(v);
      (v > 0 ? pos : neg) += v;
    }
  // Below a pixel the detector sees no features: a kernel with only one sign
  // left after underflow would answer flat images.
  if (!(pos > 0) || !(neg < 0)) {
    std::fill(k.w.begin(), k.w.end(), 0.0f);
    return k;
  }
  for (float& v : k.w) v = v > 0 ? static_cast<float>(v / pos) : (v < 0 ? static_cast<float>(v / -neg) : 0.0f);
  return k;
}

/// Convolution on a lat-long grid (wrap in x, clamp in y); `transpose`
/// applies the kernel rotated by 90 degrees (for the y derivatives).
float convolve(const std::vector<float>& src, int W, int H, int x, int y, const Kernel& k, bool transpose = false) {
  float s = 0;
  for (int dy = -k.r; dy <= k.r; ++dy) {
    const int yy = std::clamp(y + dy, 0, H - 1);
    for (int dx = -k.r; dx <= k.r; ++dx) {
      const int xx = ((x + dx) % W + W) % W;
      s += (transpose ? k.at(dy, dx) : k.at(dx, dy)) * src[std::size_t(yy) * W + xx];
    }
  }
  return s;
}

}  // namespace

FlipResult flip(const Image& reference, const Image& test, double ppd, const std::vector<char>& mask) {
  if (reference.width != test.width || reference.height != test.height)
    throw std::invalid_argument("flip: images differ in size");
  const int W = reference.width, H = reference.height;
  if (ppd <= 0) ppd = W / 360.0;
  const std::size_t n = std::size_t(W) * H;
  // YCxCz planes of both images.
  auto to_opponent = [&](const Image& im) {
    std::array<std::vector<float>, 3> p;
    for (auto& v : p) v.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      V3 c;
      for (int k = 0; k < 3; ++k) {
        float v = im.pixels[i * im.channels + std::min(k, im.channels - 1)];
        v = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
        c[k] = srgb_to_linear(linear_to_srgb(v));  // what an 8-bit display would show, linearised
      }
      const V3 o = xyz_to_ycxcz(lin_to_xyz(c));
      for (int k = 0; k < 3; ++k) p[k][i] = o[k];
    }
    return p;
  };
  const auto ref = to_opponent(reference), tst = to_opponent(test);
  const Kernel csf[3] = {csf_kernel(ppd, 1, 0.0047, 0, 1e-5), csf_kernel(ppd, 1, 0.0053, 0, 1e-5),
                         csf_kernel(ppd, 34.1, 0.04, 13.5, 0.025)};
  const Kernel edge = feature_kernel(ppd, false), point = feature_kernel(ppd, true);
  const float qc = 0.7f, qf = 0.5f, pc = 0.4f, pt = 0.95f;
  const float cmax =
      std::pow(hyab(hunt(xyz_to_lab(lin_to_xyz({0, 1, 0}))), hunt(xyz_to_lab(lin_to_xyz({0, 0, 1})))), qc);
  // Normalised luminance for the feature path.
  std::vector<float> yr(n), yt(n);
  for (std::size_t i = 0; i < n; ++i) yr[i] = (ref[0][i] + 16.0f) / 116.0f, yt[i] = (tst[0][i] + 16.0f) / 116.0f;

  FlipResult res;
  res.map = Image(W, H, 1);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      auto filtered_lab = [&](const std::array<std::vector<float>, 3>& p) {
        V3 o;
        for (int k = 0; k < 3; ++k) o[k] = convolve(p[k], W, H, x, y, csf[k]);
        V3 lin = xyz_to_lin(ycxcz_to_xyz(o));
        for (float& v : lin) v = std::clamp(v, 0.0f, 1.0f);
        return hunt(xyz_to_lab(lin_to_xyz(lin)));
      };
      const float de = std::pow(hyab(filtered_lab(ref), filtered_lab(tst)), qc);
      const float ec =
          de < pc * cmax ? pt / (pc * cmax) * de : pt + (de - pc * cmax) / (cmax - pc * cmax) * (1.0f - pt);
      auto magnitude = [&](const std::vector<float>& l, const Kernel& k) {
        const float gx = convolve(l, W, H, x, y, k), gy = convolve(l, W, H, x, y, k, true);
        return std::sqrt(gx * gx + gy * gy);
      };
      const float df = std::max(std::abs(magnitude(yr, edge) - magnitude(yt, edge)),
                                std::abs(magnitude(yr, point) - magnitude(yt, point)));
      const float ef = std::pow(df / std::sqrt(2.0f), qf);
      res.map.at(x, y)[0] = std::pow(ec, 1.0f - ef);
    }
  });
  double sum = 0, wsum = 0;
  for (int y = 0; y < H; ++y) {
    const double w = latlong_row_weight(y, H);
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      if (!mask.empty() && !mask[i]) continue;
      sum += w * res.map.pixels[i];
      wsum += w;
    }
  }
  res.mean = wsum > 0 ? sum / wsum : 0.0;
  return res;
}

}  // namespace projector
