// Probe depth maps: the Euclidean distance in metres from the probe centre to
// the first surface along each direction (CONTRACT.md); +infinity where there
// is none. Lat-long (W x W/2) or cube map (six res x res faces).
//
// Encodings model what a file can hold (`encode`/`decode` are what writing
// and reading do, so their error can be measured in memory):
//   f32    float, exact
//   f16    half float: relative step ~1e-3 (4.9e-4 max), overflows at 65504 m
//   u16    16-bit logarithmic between `near` and `far`: relative step
//          ln(far/near)/65534 (1.5e-4 for 5 cm..1 km); 65535 = no surface
//   rgba8  the distance over `far` packed into four 8-bit channels as game
//          engines pack floats (EncodeFloatRGBA): float32 arithmetic and the
//          rounding of each channel slip about half a step of the top byte
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "meshprep/algo/constants.h"
#include "meshprep/util/enum_names.h"
#include "projector/raytrace/ray_scene.h"

namespace projector {

enum class DepthKind { LatLong, Cubemap };
enum class DepthEncoding { F32, F16, U16, Rgba8 };

inline constexpr meshprep::EnumTable<DepthKind, 2> kDepthKindNames{
    {{DepthKind::LatLong, "latlong"}, {DepthKind::Cubemap, "cubemap"}}};
inline constexpr meshprep::EnumTable<DepthEncoding, 4> kDepthEncodingNames{{{DepthEncoding::F32, "f32"},
                                                                            {DepthEncoding::F16, "f16"},
                                                                            {DepthEncoding::U16, "u16"},
                                                                            {DepthEncoding::Rgba8, "rgba8"}}};
inline const char* to_string(DepthKind k) { return meshprep::enum_name(kDepthKindNames, k); }
inline const char* to_string(DepthEncoding e) { return meshprep::enum_name(kDepthEncodingNames, e); }
/// Parses "latlong"/"cubemap" and "f32"/"f16"/"u16"/"rgba8"; false if unknown.
inline bool parse_depth_kind(const std::string& s, DepthKind& out) {
  return meshprep::enum_parse(kDepthKindNames, s, out);
}
inline bool parse_depth_encoding(const std::string& s, DepthEncoding& out) {
  return meshprep::enum_parse(kDepthEncodingNames, s, out);
}
/// The default resolution of a kind: 2048 wide lat-long, 512 a cube face.
inline int default_depth_res(DepthKind k) { return k == DepthKind::LatLong ? 2048 : 512; }

struct DepthMap {
  DepthKind kind = DepthKind::LatLong;
  int res = 0;                ///< lat-long: the width (height is res/2); cube map: the face size
  int width = 0, height = 0;  ///< the texel grid (cube map: 6*res x res)
  std::vector<float> distance;
  DepthEncoding encoding = DepthEncoding::F32;  ///< what the values went through
  /// u16/rgba8 range, 0 where not set: encode_decode() sets them from the
  /// map (near 0.99 x its nearest surface, at least 1e-6 x far; far 1.01 x
  /// its farthest), so that the range follows what the probe sees.
  float near = 0.0f, far = 0.0f;

  static constexpr float kNone = std::numeric_limits<float>::infinity();

  /// Texel (column, row) a direction falls in, and its angular size in radians.
  void texel(const glm::vec3& dir, int& x, int& y, float& angle) const;
  /// Distance stored in the texel that `dir` falls in.
  float lookup(const glm::vec3& dir) const;
  /// The largest distance of the 2 x 2 texels around `dir` (bilinear
  /// footprint, wrapping at the seam); `angle` gets the texel angle.
  float lookup_max2x2(const glm::vec3& dir, float& angle) const;
  /// The same for a lat-long map at lat-long coordinates `uv` in [0, 1]^2.
  float lookup_max2x2_uv(const glm::vec2& uv, float& angle) const;
  /// Unit direction through the centre of texel (x, y).
  glm::dvec3 texel_direction(int x, int y) const;
  /// Largest finite distance (0 when there is none).
  float max_finite() const;
};

std::ostream& operator<<(std::ostream& os, const DepthMap& d);

/// Bakes a depth map from `center` with one ray through every texel centre.
/// Deterministic whatever the thread count.
DepthMap bake_depth(const RayScene& scene, const glm::dvec3& center, DepthKind kind, int res);

/// The map as `encoding` stores and gives it back (quantised values).
/// Unset `near` and `far` (0) for u16/rgba8 are set as DepthMap states.
DepthMap encode_decode(const DepthMap& map, DepthEncoding encoding);

/// The u16 / rgba8 range encode_decode() gives a map whose surfaces lie
/// from `nearest` to `farthest` metres (nearest <= 0 or infinite, farthest
/// <= 0: none): far 1.01 x farthest (1 m without surfaces), near 0.99 x
/// nearest (half of far without one), at least 1e-6 x far.
struct DepthRange {
  float near = 0, far = 0;
};
DepthRange encoding_range(float nearest, float farthest);

/// f16's largest finite value: no distance beyond it can be stored.
constexpr float kF16Max = 65504.0f;

/// Why `encoding` cannot hold `map`, or empty when it can: f16 holds no
/// distance above 65504 m (it would come back as "no surface", letting
/// every point behind it through). u16 and rgba8 hold any range, with the
/// relative error encoding_relative_error() states (which the bias covers).
std::string encoding_range_problem(const DepthMap& map, DepthEncoding encoding);

/// An encoding's relative error as two terms: constant + over_distance / d
/// (rgba8's step is absolute, the others' relative).
struct EncodingError {
  float constant = 0, over_distance = 0;
};
EncodingError encoding_error(const DepthMap& map);

/// Relative precision of an encoding at distance d over the map's range:
/// an upper bound on |decoded - d| / d used by the visibility bias.
float encoding_relative_error(const DepthMap& map, float d);

/// File name extension for an encoding: ".exr" (f32, f16) or ".png".
const char* depth_file_extension(DepthEncoding e);

/// Writes `map` encoded as `encoding` (EXR or PNG by the extension rule
/// above; kind, encoding and range in the file's metadata). Atomic.
void write_depth_map(const std::string& path, const DepthMap& map, DepthEncoding encoding);
/// Reads a depth map written by write_depth_map; a single-channel float EXR
/// without panoprep metadata is taken as a lat-long f32 map. InputError on
/// anything else.
DepthMap read_depth_map(const std::string& path);

/// Visibility of a surface point from a probe through its depth map.
/// Every term follows the point's distance from the probe, so that a scene
/// and its layout scaled together are judged alike (docs/numerics.md).
struct DepthBias {
  float distance = 1e-3f;      ///< x the distance (1 cm at 10 m: SIBR's 1e-2 m at a room's scale)
  float slope = 0.5f;          ///< x the distance a texel spans on the surface at this incidence
  float relative = 2.0f;       ///< x the encoding's relative error
  float max_slope_tan = 4.0f;  ///< beyond ~76 degrees the 2 x 2 maximum covers the slope
};
std::ostream& operator<<(std::ostream& os, const DepthBias& b);

/// True when `point` (at `dist` from the probe along unit `dir`, surface
/// normal `n` facing either way) is not behind what the depth map stores.
bool depth_visible(const DepthMap& map, const glm::vec3& dir, float dist, float cos_incidence,
                   const DepthBias& bias = {});
/// The same for a lat-long map, given the direction's lat-long coordinates
/// (shared with the colour lookup of the same probe).
inline bool depth_visible_uv(const DepthMap& map, const glm::vec2& uv, float dist, float cos_incidence,
                             const DepthBias& bias = {});

// Inline: the renderer calls these once or twice a pixel.
inline float DepthMap::lookup_max2x2_uv(const glm::vec2& uv, float& angle) const {
  const float fx = uv.x * width - 0.5f, fy = uv.y * height - 0.5f;
  int x0 = static_cast<int>(std::floor(fx));
  int x1 = x0 + 1;
  x0 = x0 < 0 ? x0 + width : (x0 >= width ? x0 - width : x0);  // wrap at the seam
  x1 = x1 >= width ? x1 - width : x1;
  angle = meshprep::kPiF / height;
  const int y0 = std::clamp(static_cast<int>(std::floor(fy)), 0, height - 1);
  const int y1 = std::min(y0 + 1, height - 1);
  const float* r0 = &distance[std::size_t(y0) * width];
  const float* r1 = &distance[std::size_t(y1) * width];
  return std::max(std::max(r0[x0], r0[x1]), std::max(r1[x0], r1[x1]));
}

namespace detail {
inline bool visible_given(const DepthMap& map, float stored, float angle, float dist, float cos_incidence,
                          const DepthBias& b) {
  if (!(stored < DepthMap::kNone)) return true;  // nothing stored: nothing in front
  const float c = std::clamp(std::abs(cos_incidence), 1e-3f, 1.0f);
  const float tan_inc = std::min(std::sqrt(1.0f - c * c) / c, b.max_slope_tan);
  const float rel = map.encoding == DepthEncoding::F32 ? 1e-6f : encoding_relative_error(map, dist);
  const float bias = (b.distance + b.slope * angle * tan_inc + b.relative * rel) * dist;
  return dist <= stored + bias;
}
}  // namespace detail

inline bool depth_visible_uv(const DepthMap& map, const glm::vec2& uv, float dist, float cos_incidence,
                             const DepthBias& b) {
  float angle;
  const float stored = map.lookup_max2x2_uv(uv, angle);
  return detail::visible_given(map, stored, angle, dist, cos_incidence, b);
}

}  // namespace projector
