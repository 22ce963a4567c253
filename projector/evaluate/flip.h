// LDR-FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating
// Images", HPG 2020), implemented from the paper for lat-long images: a
// perceptual per-pixel error in [0, 1].
//
// Colour path: sRGB -> YCxCz, spatial contrast-sensitivity filters sized by
// pixels per degree, back to linear RGB clamped to the unit cube, CIELAB with
// the Hunt adjustment, HyAB distance, raised to 0.7 and redistributed (pc 0.4,
// pt 0.95) against the green-blue distance. Feature path: edges and points of
// the normalised luminance (Gaussian derivatives, w = 0.082 degrees), their
// magnitude difference over sqrt 2, raised to 0.5. Error = colour^(1 - feature).
// Filters wrap in longitude and clamp in latitude; the mean weights pixels by
// the lat-long row weights.
#pragma once

#include <vector>

#include "projector/image/image.h"

namespace projector {

struct FlipResult {
  double mean = 0;  ///< weighted mean over the mask
  Image map;        ///< per-pixel error, 1 channel
};

/// `reference` and `test` are linear colour (encoded to sRGB and clamped
/// here). `ppd`: pixels per degree of visual angle; 0 takes a lat-long
/// image's own, width / 360.
FlipResult flip(const Image& reference, const Image& test, double ppd = 0, const std::vector<char>& mask = {});

}  // namespace projector
