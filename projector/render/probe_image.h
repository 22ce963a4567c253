// A probe's 360 colour image held once, compactly: half-float RGB, 6 bytes a
// texel, with a mip pyramid (+ 1/3): an 8192 x 4096 probe is 268 MB. Lookups
// wrap in longitude and clamp in latitude, so there is no crack at the seam
// or the poles.
//
// Filters (LookupFilter):
// - nearest: the texel a direction falls in;
// - bilinear: the four texels around;
// - footprint: matched to the area the viewer's pixel covers in the probe
//   image, `lod` = log2 of its side in texels. Catmull-Rom bicubic up to a
//   footprint of two texels (lod < 1: the probe is about as sharp as the
//   viewer or magnified, where bilinear blurs), trilinear on the pyramid above
//   (minified, where a point lookup aliases). The default (docs/projector.md
//   has what it measured against bilinear between probes).
#pragma once

#include <Imath/half.h>

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "meshprep/util/enum_names.h"
#include "projector/image/image.h"

namespace projector {

enum class LookupFilter { Nearest, Bilinear, Footprint };
inline constexpr meshprep::EnumTable<LookupFilter, 3> kLookupFilterNames{
    {{LookupFilter::Nearest, "nearest"}, {LookupFilter::Bilinear, "bilinear"}, {LookupFilter::Footprint, "footprint"}}};
inline const char* to_string(LookupFilter f) { return meshprep::enum_name(kLookupFilterNames, f); }
inline bool parse_lookup_filter(const std::string& s, LookupFilter& out) {
  return meshprep::enum_parse(kLookupFilterNames, s, out);
}

class ProbeImage {
 public:
  ProbeImage() = default;
  /// From a linear RGB(A) lat-long image (W = 2H).
  explicit ProbeImage(const Image& im);

  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  bool empty() const { return levels_.empty(); }
  int levels() const { return static_cast<int>(levels_.size()); }
  std::size_t bytes() const;

  /// Bilinear colour along unit direction `dir`.
  glm::vec3 sample(const glm::vec3& dir) const;
  /// Bilinear colour at lat-long coordinates `uv` in [0, 1]^2 (see uv()).
  glm::vec3 sample_uv(const glm::vec2& uv) const { return bilinear(0, uv); }
  /// Trilinear colour at `uv`: `lod` is log2 of the footprint's side in
  /// level-0 texels (<= 0: bilinear on level 0).
  glm::vec3 sample_uv_lod(const glm::vec2& uv, float lod) const;
  /// Catmull-Rom bicubic colour at `uv` on level 0, clamped at zero against
  /// the filter's overshoot. Interpolates: texel centres come back exactly.
  glm::vec3 sample_bicubic_uv(const glm::vec2& uv) const;
  /// The footprint filter (see above).
  glm::vec3 sample_footprint(const glm::vec2& uv, float lod) const {
    return lod < 1.0f ? sample_bicubic_uv(uv) : sample_uv_lod(uv, lod);
  }
  /// Colour of the texel `dir` falls in (the naive lookup, for comparison).
  glm::vec3 sample_nearest(const glm::vec3& dir) const;
  /// Continuous lat-long coordinates of `dir` in [0,1]^2 (u right, v down).
  glm::vec2 uv(const glm::vec3& dir) const;

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<Imath::half> texels;  ///< RGB, and one spare half at the end (4-half loads)
  };
  glm::vec3 bilinear(int level, const glm::vec2& uv) const;
  std::vector<Level> levels_;  ///< 0: the image; each next a 2 x 2 box of the one before
};

}  // namespace projector
