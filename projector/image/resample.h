// Area resampling of images: each output pixel the mean of the input area
// it covers (a box filter of the size ratio), for images made smaller.
#pragma once

#include "projector/image/image.h"

namespace projector {

/// `im` at `width` x `height` (each at most the input's), every output
/// pixel the mean of the input pixels under it, weighted by their overlap
/// in pixels (an equirect image's output rows span the latitudes of the
/// input rows they cover, and no pixel crosses the seam). The input itself
/// when the size is its own. Throws std::invalid_argument for a size of 0 or above the
/// input's.
Image downsample(const Image& im, int width, int height);

}  // namespace projector
