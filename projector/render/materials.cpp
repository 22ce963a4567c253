#include "projector/render/materials.h"
#include "projector/image/codec/codec.h"

#include <cmath>

#include "meshprep/error.h"
#include "meshprep/util/log.h"

namespace projector {

namespace {
Image decode_memory(const std::vector<std::uint8_t>& bytes, const std::string& mime) {
  const std::string name = mime == "image/jpeg" ? "embedded.jpg" : "embedded.png";
  std::string err;
  codec::Input in(name, bytes.data(), bytes.size(), false, "", &err);
  if (!in) return {};
  const codec::Header& spec = in.header();
  if (spec.width <= 0 || spec.height <= 0 || spec.channels <= 0 || spec.width > 32768 || spec.height > 32768) return {};
  Image im(spec.width, spec.height, spec.channels);
  if (!in.read(codec::Pixel::Float, im.pixels.data(), &err)) return {};
  const int cc = std::min(spec.channels, 3);
  for (std::size_t p = 0; p < im.pixels.size(); p += im.channels)
    for (int c = 0; c < cc; ++c) im.pixels[p + c] = srgb_to_linear(im.pixels[p + c]);
  return im;
}

glm::vec4 sample_repeat(const Image& im, glm::vec2 uv) {
  const float x = (uv.x - std::floor(uv.x)) * im.width - 0.5f, y = (uv.y - std::floor(uv.y)) * im.height - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y), ax = x - fx, ay = y - fy;
  auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
  const int x0 = wrap(int(fx), im.width), x1 = wrap(int(fx) + 1, im.width);
  const int y0 = wrap(int(fy), im.height), y1 = wrap(int(fy) + 1, im.height);
  auto t = [&](int xx, int yy) {
    const float* p = im.at(xx, yy);
    return glm::vec4(p[0], im.channels > 1 ? p[1] : p[0], im.channels > 2 ? p[2] : p[0], im.channels > 3 ? p[3] : 1.0f);
  };
  return glm::mix(glm::mix(t(x0, y0), t(x1, y0), ax), glm::mix(t(x0, y1), t(x1, y1), ax), ay);
}
}  // namespace

MaterialSampler::MaterialSampler(const meshprep::Mesh& mesh) : mesh_(mesh), textures_(mesh.materials.size()) {
  for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
    const meshprep::Material& m = mesh.materials[i];
    if (!m.texture_data.empty()) {
      textures_[i] = decode_memory(m.texture_data, m.texture_mime);
      if (textures_[i].empty()) meshprep::log::warn("material " + m.name + ": embedded texture cannot be decoded");
    } else if (!m.texture_path.empty()) {
      try {
        textures_[i] = read_image(m.texture_path);
      } catch (const meshprep::InputError& e) {
        meshprep::log::warn(std::string(e.what()) + " (texture of material " + m.name + ")");
      }
    }
  }
}

std::size_t MaterialSampler::textures_decoded() const {
  std::size_t n = 0;
  for (const auto& t : textures_) n += !t.empty();
  return n;
}

glm::vec4 MaterialSampler::albedo(const Hit& h) const {
  const meshprep::Mesh& m = mesh_;
  const glm::uvec3 f = m.faces[h.face];
  const float w0 = 1.0f - h.u - h.v;
  // Without a material: the vertex colour alone, or a light grey.
  glm::vec4 c = m.has_colors() ? glm::vec4(1.0f) : glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  if (m.has_face_materials() && m.face_material[h.face] != meshprep::kNoMaterial) {
    const std::uint32_t mi = m.face_material[h.face];
    c = m.materials[mi].base_color;
    if (!textures_[mi].empty() && m.has_uv0())
      c *= sample_repeat(textures_[mi], w0 * m.uv0[f.x] + h.u * m.uv0[f.y] + h.v * m.uv0[f.z]);
  }
  if (m.has_colors()) c *= w0 * m.colors[f.x] + h.u * m.colors[f.y] + h.v * m.colors[f.z];
  return c;
}

}  // namespace projector
