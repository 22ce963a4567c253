#include "projector/image/resample.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace projector {

namespace {

/// For output cell i of n over an axis of m input cells: the input cells it
/// covers and their overlaps (summing to 1).
struct Span {
  int first = 0;
  std::vector<double> weight;
};

std::vector<Span> spans(int m, int n) {
  std::vector<Span> out(static_cast<std::size_t>(n));
  const double scale = double(m) / n;
  for (int i = 0; i < n; ++i) {
    const double lo = i * scale, hi = (i + 1) * scale;
    Span& s = out[std::size_t(i)];
    s.first = static_cast<int>(std::floor(lo));
    for (int k = s.first; k < m && k < hi; ++k)
      s.weight.push_back((std::min(hi, k + 1.0) - std::max(lo, double(k))) / scale);
  }
  return out;
}

}  // namespace

Image downsample(const Image& im, int width, int height) {
  if (width <= 0 || height <= 0 || width > im.width || height > im.height)
    throw std::invalid_argument("cannot downsample a " + std::to_string(im.width) + " x " + std::to_string(im.height) +
                                " image to " + std::to_string(width) + " x " + std::to_string(height));
  if (width == im.width && height == im.height) return im;
  const std::vector<Span> sx = spans(im.width, width), sy = spans(im.height, height);
  const int c = im.channels;
  // Rows first (width), then columns (height).
  Image rows(width, im.height, c);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < width; ++x) {
      float* o = rows.at(x, y);
      const Span& s = sx[std::size_t(x)];
      for (std::size_t k = 0; k < s.weight.size(); ++k) {
        const float* p = im.at(s.first + int(k), y);
        for (int ch = 0; ch < c; ++ch) o[ch] += static_cast<float>(s.weight[k] * p[ch]);
      }
    }
  Image out(width, height, c);
  for (int y = 0; y < height; ++y) {
    const Span& s = sy[std::size_t(y)];
    for (std::size_t k = 0; k < s.weight.size(); ++k)
      for (int x = 0; x < width; ++x) {
        const float* p = rows.at(x, s.first + int(k));
        float* o = out.at(x, y);
        for (int ch = 0; ch < c; ++ch) o[ch] += static_cast<float>(s.weight[k] * p[ch]);
      }
  }
  return out;
}

}  // namespace projector
