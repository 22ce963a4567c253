
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "meshprep/error.h"
#include "projector/image/codec/codec.h"
#include "projector/image/image.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const Image& im) {
  return os << "Image[" << im.width << "x" << im.height << "x" << im.channels << "]";
}

Image rgb_only(const Image& im) {
  Image out(im.width, im.height, 3);
  const int n = std::min(im.channels, 3);
  for (std::size_t p = 0, q = 0; q < out.pixels.size(); p += im.channels, q += 3)
    for (int c = 0; c < 3; ++c) out.pixels[q + c] = im.pixels[p + std::min(c, n - 1)];
  return out;
}

float linear_to_srgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}
float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

namespace {
bool is_float_format(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".exr" || ext == ".hdr";
}
}  // namespace

Image read_image(const std::string& path, ImageKind kind) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw meshprep::InputError(path, "no such file");
  std::string err;
  codec::Input in(path, nullptr, 0, false, "", &err);
  if (!in) throw meshprep::InputError(path, "cannot read image: " + err);
  const codec::Header& h = in.header();
  if (h.width <= 0 || h.height <= 0 || h.channels <= 0 || h.width > 65536 || h.height > 65536)
    throw meshprep::InputError(path, "bad image size");
  Image im(h.width, h.height, h.channels);
  if (!in.read(codec::Pixel::Float, im.pixels.data(), &err))
    throw meshprep::InputError(path, "cannot read image data: " + err);
  const auto bad = std::find_if(im.pixels.begin(), im.pixels.end(), [](float v) { return !std::isfinite(v); });
  if (bad != im.pixels.end()) {
    const std::size_t i = std::size_t(bad - im.pixels.begin()), px = i / std::size_t(im.channels);
    throw meshprep::InputError(path, std::string("a non-finite value (") + (std::isnan(*bad) ? "NaN" : "Inf") +
                                         ") at pixel (" + std::to_string(px % std::size_t(im.width)) + ", " +
                                         std::to_string(px / std::size_t(im.width)) + "), channel " +
                                         std::to_string(i % std::size_t(im.channels)));
  }
  const bool eight_bit = h.bytes_per_channel == 1;
  if (kind == ImageKind::LinearColor && eight_bit) {
    const int color_channels = std::min(h.channels, 3);
    for (std::size_t p = 0; p < im.pixels.size(); p += im.channels)
      for (int c = 0; c < color_channels; ++c) im.pixels[p + c] = srgb_to_linear(im.pixels[p + c]);
  }
  return im;
}

void write_image(const std::string& path, const Image& im, ImageKind kind) {
  const bool fl = is_float_format(path);
  codec::WriteSpec spec;
  spec.width = im.width, spec.height = im.height, spec.channels = im.channels;
  spec.file = fl ? codec::Pixel::Float : codec::Pixel::U8;
  if (im.channels == 4) spec.alpha_channel = 3;
  const float* data = im.pixels.data();
  std::vector<float> converted;
  if (!fl && kind == ImageKind::LinearColor) {
    converted = im.pixels;
    const int color_channels = std::min(im.channels, 3);
    for (std::size_t i = 0; i < converted.size(); i += im.channels)
      for (int c = 0; c < color_channels; ++c) converted[i + c] = linear_to_srgb(converted[i + c]);
    data = converted.data();
  }
  codec::write_file(path, spec, data, "image");
}

}  // namespace projector
