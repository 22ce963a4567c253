// Image differences on lat-long images, weighted by solid angle.
//
// WS-PSNR (JVET 360Lib): 10 log10(1 / (sum w e^2 / sum w)) with row weights
// cos((j + 0.5 - H/2) pi / H), over the pixels of `mask` (all when empty),
// colour clamped to [0, 1]; +infinity when the images are equal there.
// SSIM (Wang et al. 2004): 11 x 11 Gaussian window, sigma 1.5, K1 = 0.01,
// K2 = 0.03, dynamic range 1, on the luminance of the sRGB-encoded colour
// (what a viewer sees); the window wraps in longitude and clamps in latitude;
// the SSIM map is averaged with the same row weights over `mask`.
#pragma once

#include <vector>

#include "projector/image/image.h"

namespace projector {

/// Mask of the pixels whose alpha (channel 3) is above zero.
std::vector<char> coverage_mask(const Image& im);

double ws_psnr(const Image& a, const Image& b, const std::vector<char>& mask = {});

struct SsimResult {
  double mean = 1.0;  ///< weighted mean over the mask
  Image map;          ///< per-pixel SSIM (1 channel)
};
SsimResult ssim(const Image& a, const Image& b, const std::vector<char>& mask = {});

/// Per-pixel absolute error of the clamped colours (mean over RGB), 1 channel.
Image abs_error(const Image& a, const Image& b);

/// A false-colour rendering of a 1-channel image over [lo, hi] (dark blue to
/// yellow); pixels outside `mask` are black.
Image heatmap(const Image& values, float lo, float hi, const std::vector<char>& mask = {});

}  // namespace projector
