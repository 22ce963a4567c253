// Float images and their files (OpenImageIO, format by extension).
// Colour convention (CONTRACT.md): linear in .exr/.hdr, sRGB in 8-bit files.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace projector {

/// Interleaved float pixels, row 0 at the top.
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;

  Image() = default;
  Image(int w, int h, int c, float fill = 0.0f)
      : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c, fill) {}
  float* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * channels]; }
  const float* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * channels]; }
  bool empty() const { return pixels.empty(); }
};

std::ostream& operator<<(std::ostream& os, const Image& im);

/// The first three channels (for viewing: an alpha mask hides the sky).
Image rgb_only(const Image& im);

/// What the values of an image are, which decides the 8-bit encoding.
enum class ImageKind {
  LinearColor,  ///< sRGB-encoded in 8-bit files, as is in float files
  Data          ///< stored as is (depth, indices, masks)
};

/// Reads any image OpenImageIO reads; 8-bit colour comes back linear.
/// Throws meshprep::InputError naming the file, and the pixel and channel
/// where a value is NaN or infinite (no stage takes those as colour).
Image read_image(const std::string& path, ImageKind kind = ImageKind::LinearColor);

/// Writes through a temporary name and a rename. Throws meshprep::InputError
/// when the file cannot be written.
void write_image(const std::string& path, const Image& im, ImageKind kind = ImageKind::LinearColor);

float linear_to_srgb(float v);
float srgb_to_linear(float v);

}  // namespace projector
