#include "projector/render/depth_map.h"
#include "meshprep/algo/constants.h"
#include "projector/image/codec/codec.h"

#include <Imath/half.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <vector>

#include "meshprep/error.h"
#include "projector/raytrace/cubemap.h"
#include "projector/raytrace/latlong.h"
#include "projector/render/fast_math.h"

namespace projector {

namespace {
using meshprep::kPiF;
}

void DepthMap::texel(const glm::vec3& d, int& x, int& y, float& angle) const {
  if (kind == DepthKind::LatLong) {
    // Float trigonometry is ample here: a texel of an 8K map is 7.7e-4 rad.
    const float lon = std::atan2(d.x, -d.z), lat = std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z));
    int xi = static_cast<int>((lon + kPiF) * (0.5f / kPiF) * width);
    int yi = static_cast<int>((0.5f * kPiF - lat) * (1.0f / kPiF) * height);
    xi = xi >= width ? xi - width : (xi < 0 ? xi + width : xi);  // wrap at the seam
    x = std::clamp(xi, 0, width - 1);
    y = std::clamp(yi, 0, height - 1);  // clamp at the poles
    angle = kPiF / height;
  } else {
    const CubeCoord c = cube_coords(glm::dvec3(d));
    x = c.face * res + std::clamp(static_cast<int>(c.s * res), 0, res - 1);
    y = std::clamp(static_cast<int>(c.t * res), 0, res - 1);
    angle = 2.0f / res;  // the largest texel angle, at a face centre
  }
}

float DepthMap::lookup(const glm::vec3& dir) const {
  int x, y;
  float a;
  texel(dir, x, y, a);
  return distance[std::size_t(y) * width + x];
}

glm::dvec3 DepthMap::texel_direction(int x, int y) const {
  if (kind == DepthKind::LatLong) return latlong_direction(x + 0.5, y + 0.5, width, height);
  return cube_direction(x / res, (x % res + 0.5) / res, (y + 0.5) / res);
}

float DepthMap::max_finite() const {
  float m = 0;
  for (float d : distance)
    if (std::isfinite(d)) m = std::max(m, d);
  return m;
}

std::ostream& operator<<(std::ostream& os, const DepthMap& d) {
  return os << "DepthMap[" << to_string(d.kind) << " " << d.width << "x" << d.height << ", " << to_string(d.encoding)
            << ", far " << d.far << "]";
}

std::ostream& operator<<(std::ostream& os, const DepthBias& b) {
  return os << "DepthBias[distance " << b.distance << " x d, slope " << b.slope << ", relative " << b.relative
            << ", max slope tan " << b.max_slope_tan << "]";
}

DepthMap bake_depth(const RayScene& scene, const glm::dvec3& center, DepthKind kind, int res) {
  DepthMap m;
  m.kind = kind;
  m.res = res;
  m.width = kind == DepthKind::LatLong ? res : 6 * res;
  m.height = kind == DepthKind::LatLong ? res / 2 : res;
  m.distance.assign(std::size_t(m.width) * m.height, DepthMap::kNone);
  tbb::parallel_for(0, m.height, [&](int y) {
    scene.intersect_row(
        center, m.width, [&](int x) { return m.texel_direction(x, y); },
        [&](int x, const Hit& h) {
          if (h.hit()) m.distance[std::size_t(y) * m.width + x] = h.t;
        });
  });
  return m;
}

namespace {

std::uint16_t u16_encode(float d, float near, float far) {
  if (!std::isfinite(d)) return 65535;
  const double v = std::log(std::max(d, near) / near) / std::log(far / near);
  return static_cast<std::uint16_t>(std::clamp(std::lround(v * 65534.0), 0l, 65534l));
}
float u16_decode(std::uint16_t q, float near, float far) {
  if (q == 65535) return DepthMap::kNone;
  return static_cast<float>(near * std::exp(q / 65534.0 * std::log(double(far) / near)));
}

// EncodeFloatRGBA as shaders write it, in float32, then 8-bit channels.
void rgba8_encode(float d, float far, std::uint8_t out[4]) {
  if (!std::isfinite(d)) {
    out[0] = out[1] = out[2] = out[3] = 255;
    return;
  }
  const float v = std::clamp(d / far, 0.0f, 0.99999f);
  float e[4] = {v, 255.0f * v, 65025.0f * v, 16581375.0f * v};
  for (float& c : e) c -= std::floor(c);
  e[0] -= e[1] / 255.0f;
  e[1] -= e[2] / 255.0f;
  e[2] -= e[3] / 255.0f;
  for (int k = 0; k < 4; ++k) out[k] = static_cast<std::uint8_t>(std::clamp(std::lround(e[k] * 255.0f), 0l, 255l));
}
float rgba8_decode(const std::uint8_t c[4], float far) {
  if (c[0] == 255 && c[1] == 255 && c[2] == 255 && c[3] == 255) return DepthMap::kNone;
  const float v = c[0] / 255.0f + c[1] / 65025.0f + c[2] / 16581375.0f + c[3] / 4228250625.0f;
  return v * far;
}

/// The nearest surface the map holds (+inf when none).
float nearest_surface(const DepthMap& m) {
  float nearest = std::numeric_limits<float>::infinity();
  for (const float d : m.distance)
    if (d > 0 && d < nearest) nearest = d;
  return nearest;
}

}  // namespace

DepthMap encode_decode(const DepthMap& map, DepthEncoding enc) {
  DepthMap out = map;
  out.encoding = enc;
  if (enc == DepthEncoding::U16 || enc == DepthEncoding::Rgba8) {
    // A range set on the map is kept (a map read back re-encodes as it was).
    const DepthRange r = encoding_range(nearest_surface(map), map.max_finite());
    out.far = map.far > 0 ? map.far : r.far;
    out.near = map.near > 0 ? map.near : std::max(r.near, 1e-6f * out.far);
  }
  for (float& d : out.distance) {
    switch (enc) {
      case DepthEncoding::F32:
        break;
      case DepthEncoding::F16:
        d = static_cast<float>(Imath::half(d));
        break;
      case DepthEncoding::U16:
        d = u16_decode(u16_encode(d, out.near, out.far), out.near, out.far);
        break;
      case DepthEncoding::Rgba8: {
        std::uint8_t c[4];
        rgba8_encode(d, out.far, c);
        d = rgba8_decode(c, out.far);
        break;
      }
    }
  }
  return out;
}

DepthRange encoding_range(float nearest, float farthest) {
  DepthRange r;
  r.far = farthest > 0 ? 1.01f * farthest : 1.0f;
  r.near = std::max(nearest > 0 && std::isfinite(nearest) ? 0.99f * nearest : 0.5f * r.far, 1e-6f * r.far);
  return r;
}

std::string encoding_range_problem(const DepthMap& map, DepthEncoding encoding) {
  const float far = map.max_finite();
  if (encoding == DepthEncoding::F16 && far > kF16Max) {
    std::ostringstream s;
    s << "a surface " << far << " m away is beyond f16's largest value (65504 m): use f32 or u16";
    return s.str();
  }
  return {};
}

EncodingError encoding_error(const DepthMap& m) {
  switch (m.encoding) {
    case DepthEncoding::F32:
      return {1e-6f, 0.0f};
    case DepthEncoding::F16:
      return {4.9e-4f, 0.0f};
    case DepthEncoding::U16:
      return {static_cast<float>(std::log(double(m.far) / m.near) / 65534.0) + 1e-6f, 0.0f};
    case DepthEncoding::Rgba8:
      // Measured (tests/render/depth_map_test.cpp): the float32 packing slips up to
      // about 1/255^2 of the range.
      return {1e-6f, 2.0f * m.far / 65025.0f};
  }
  return {};
}

float encoding_relative_error(const DepthMap& m, float d) {
  const EncodingError e = encoding_error(m);
  return e.over_distance > 0 ? e.constant + e.over_distance / std::max(d, 1e-6f * m.far) : e.constant;
}

const char* depth_file_extension(DepthEncoding e) {
  return e == DepthEncoding::F32 || e == DepthEncoding::F16 ? ".exr" : ".png";
}

namespace {
const char* kMetaKey = "panoprep:depth";

std::string meta_string(const DepthMap& m) {
  std::ostringstream os;
  os.precision(9);
  os << "kind=" << to_string(m.kind) << " res=" << m.res << " encoding=" << to_string(m.encoding) << " near=" << m.near
     << " far=" << m.far;
  return os.str();
}
}  // namespace

void write_depth_map(const std::string& path, const DepthMap& map, DepthEncoding enc) {
  const DepthMap m = encode_decode(map, enc);
  const std::size_t n = m.distance.size();
  codec::WriteSpec spec;
  spec.width = m.width, spec.height = m.height;
  const void* data = nullptr;
  std::vector<std::uint16_t> q16;
  std::vector<std::uint8_t> q8;
  if (enc == DepthEncoding::F32 || enc == DepthEncoding::F16) {
    spec.channels = 1, spec.data = codec::Pixel::Float;
    spec.file = enc == DepthEncoding::F16 ? codec::Pixel::Half : codec::Pixel::Float;
    spec.channel_names = {"Z"};
    data = m.distance.data();
  } else if (enc == DepthEncoding::U16) {
    q16.resize(n);
    for (std::size_t i = 0; i < n; ++i) q16[i] = u16_encode(map.distance[i], m.near, m.far);
    spec.channels = 1, spec.data = spec.file = codec::Pixel::U16;
    data = q16.data();
  } else {
    q8.resize(n * 4);
    for (std::size_t i = 0; i < n; ++i) rgba8_encode(map.distance[i], m.far, &q8[4 * i]);
    spec.channels = 4, spec.data = spec.file = codec::Pixel::U8;
    spec.unassociated_alpha = true;  // the fourth channel is data, not coverage: no (un)premultiplication
    data = q8.data();
  }
  spec.attributes = {{kMetaKey, meta_string(m)}, {"ImageDescription", "panoprep depth map: " + meta_string(m)}};
  codec::write_file(path, spec, data, "depth map");
}

DepthMap read_depth_map(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw meshprep::InputError(path, "no such file");
  std::string err;
  codec::Input in(path, nullptr, 0, true, kMetaKey, &err);  // rgba8 maps carry data in alpha
  if (!in) throw meshprep::InputError(path, "cannot read depth map: " + err);
  const codec::Header& spec = in.header();
  DepthMap m;
  std::string meta = spec.meta;
  if (meta.empty()) {
    const std::string desc = spec.description;
    const auto at = desc.find("kind=");
    if (at != std::string::npos) meta = desc.substr(at);
  }
  std::string kind = "latlong", enc = "f32";
  if (!meta.empty()) {
    std::istringstream is(meta);
    std::string tok;
    while (is >> tok) {
      const auto eq = tok.find('=');
      if (eq == std::string::npos) continue;
      const std::string k = tok.substr(0, eq), v = tok.substr(eq + 1);
      if (k == "kind")
        kind = v;
      else if (k == "encoding")
        enc = v;
      else if (k == "res")
        m.res = std::atoi(v.c_str());
      else if (k == "near")
        m.near = std::strtof(v.c_str(), nullptr);
      else if (k == "far")
        m.far = std::strtof(v.c_str(), nullptr);
    }
  } else if (spec.bytes_per_channel < 2 || spec.channels != 1) {
    throw meshprep::InputError(path, "not a panoprep depth map (no metadata, not a 1-channel float image)");
  }
  if (!parse_depth_kind(kind, m.kind) || !parse_depth_encoding(enc, m.encoding))
    throw meshprep::InputError(path, "bad depth map metadata '" + meta + "'");
  m.width = spec.width;
  m.height = spec.height;
  if (m.kind == DepthKind::LatLong) {
    if (m.width != 2 * m.height) throw meshprep::InputError(path, "a lat-long depth map must be twice as wide as high");
    m.res = m.width;
  } else {
    if (m.width != 6 * m.height) throw meshprep::InputError(path, "a cube-map depth map must be 6 faces side by side");
    m.res = m.height;
  }
  if ((m.encoding == DepthEncoding::U16 || m.encoding == DepthEncoding::Rgba8) && !(m.far > m.near && m.near > 0))
    throw meshprep::InputError(path, "depth map range (near/far) is missing or bad");
  const std::size_t n = std::size_t(m.width) * m.height;
  m.distance.resize(n);
  bool ok = true;
  if (m.encoding == DepthEncoding::F32 || m.encoding == DepthEncoding::F16) {
    std::vector<float> buf(n * spec.channels);
    ok = in.read(codec::Pixel::Float, buf.data(), &err);
    for (std::size_t i = 0; i < n; ++i) {
      const float d = buf[i * spec.channels];
      m.distance[i] = std::isnan(d) || d < 0 ? DepthMap::kNone : d;
    }
  } else if (m.encoding == DepthEncoding::U16) {
    if (spec.channels != 1) throw meshprep::InputError(path, "a u16 depth map has one channel");
    std::vector<std::uint16_t> buf(n);
    ok = in.read(codec::Pixel::U16, buf.data(), &err);
    for (std::size_t i = 0; i < n; ++i) m.distance[i] = u16_decode(buf[i], m.near, m.far);
  } else {
    if (spec.channels != 4) throw meshprep::InputError(path, "an rgba8 depth map has four channels");
    std::vector<std::uint8_t> buf(n * 4);
    ok = in.read(codec::Pixel::U8, buf.data(), &err);
    for (std::size_t i = 0; i < n; ++i) m.distance[i] = rgba8_decode(&buf[4 * i], m.far);
  }
  if (!ok) throw meshprep::InputError(path, "cannot read depth map data: " + err);
  return m;
}

float DepthMap::lookup_max2x2(const glm::vec3& d, float& angle) const {
  if (kind == DepthKind::LatLong) return lookup_max2x2_uv(fast_latlong_uv(d), angle);
  int x0, x1, y0, y1;
  const CubeCoord c = cube_coords(glm::dvec3(d));
  const float fx = static_cast<float>(c.s) * res - 0.5f;
  const float fy = static_cast<float>(c.t) * res - 0.5f;
  x0 = std::clamp(static_cast<int>(std::floor(fx)), 0, res - 1);  // clamp at face edges
  x1 = std::min(x0 + 1, res - 1);
  x0 += c.face * res;
  x1 += c.face * res;
  angle = 2.0f / res;
  y0 = std::clamp(static_cast<int>(std::floor(fy)), 0, height - 1);
  y1 = std::min(y0 + 1, height - 1);
  const float* r0 = &distance[std::size_t(y0) * width];
  const float* r1 = &distance[std::size_t(y1) * width];
  return std::max(std::max(r0[x0], r0[x1]), std::max(r1[x0], r1[x1]));
}

bool depth_visible(const DepthMap& map, const glm::vec3& dir, float dist, float cos_incidence, const DepthBias& b) {
  // The largest of the four texels around the lookup: on any smooth surface
  // the point's distance lies between those of the texel centres about it,
  // so grazing surfaces need no large slope bias (which would let points
  // behind occluder edges through).
  float angle;
  const float stored = map.lookup_max2x2(dir, angle);
  return detail::visible_given(map, stored, angle, dist, cos_incidence, b);
}

}  // namespace projector
