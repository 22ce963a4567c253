// glTF 2.0 writer (.glb, or .gltf with its buffer embedded as a data URI).
// One mesh with a primitive per material over shared vertex accessors.
// Positions are float32; a scene far from the origin is written relative to
// a node translation (kept in double by readers) so that it keeps its detail.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "meshprep/io/formats.h"

namespace meshprep::io {

namespace {

using nlohmann::json;

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8) | std::uint8_t(in[i + 2]);
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i < in.size()) {
    std::uint32_t v = std::uint8_t(in[i]) << 16;
    if (i + 1 < in.size()) v |= std::uint8_t(in[i + 1]) << 8;
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

class BufferBuilder {
 public:
  /// Appends a 4-byte aligned bufferView and returns its index.
  int add_view(const void* data, std::size_t size, int target, json& views) {
    while (bin_.size() % 4) bin_.push_back('\0');
    json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
    if (target) v["target"] = target;
    bin_.append(static_cast<const char*>(data), size);
    views.push_back(v);
    return static_cast<int>(views.size()) - 1;
  }
  std::string& bin() { return bin_; }

 private:
  std::string bin_;
};

/// Rebase origin: zero near the origin; else the bounds centre rounded to a
/// power-of-two grid so that float offsets stay exact where they can.
glm::dvec3 choose_origin(const Box3& b) {
  if (b.empty()) return glm::dvec3(0.0);
  const glm::dvec3 c = b.center();
  const double far = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)});
  if (far < 1e4) return glm::dvec3(0.0);
  const double step = std::exp2(std::floor(std::log2(std::max(b.diagonal(), 1.0))));
  return glm::round(c / step) * step;
}

}  // namespace

std::string write_gltf(const Mesh& mesh, bool binary, const std::string& path, Diagnostics& diag) {
  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "panoprep"}};
  json views = json::array(), accessors = json::array();
  BufferBuilder buf;
  const std::size_t nv = mesh.vertex_count();
  const glm::dvec3 origin = choose_origin(mesh.bounds());

  json attributes = json::object();
  // Vertices no face uses are not written (the validator flags them).
  if (nv > 0 && mesh.face_count() > 0) {
    std::vector<float> pos(nv * 3);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (std::size_t i = 0; i < nv; ++i) {
      const glm::vec3 p(mesh.positions[i] - origin);
      std::memcpy(&pos[3 * i], &p, 12);
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    int v = buf.add_view(pos.data(), pos.size() * 4, 34962, views);
    accessors.push_back({{"bufferView", v},
                         {"componentType", 5126},
                         {"count", nv},
                         {"type", "VEC3"},
                         {"min", {lo.x, lo.y, lo.z}},
                         {"max", {hi.x, hi.y, hi.z}}});
    attributes["POSITION"] = accessors.size() - 1;
    if (mesh.has_normals()) {
      // The validator requires unit normals: zero ones become +Y.
      std::vector<glm::vec3> n(nv);
      for (std::size_t i = 0; i < nv; ++i) {
        const float len = glm::length(mesh.normals[i]);
        n[i] = len > 1e-12f && std::isfinite(len) ? mesh.normals[i] / len : glm::vec3(0, 1, 0);
      }
      v = buf.add_view(n.data(), nv * 12, 34962, views);
      accessors.push_back({{"bufferView", v}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}});
      attributes["NORMAL"] = accessors.size() - 1;
    }
    if (mesh.has_uv0()) {
      v = buf.add_view(mesh.uv0.data(), nv * 8, 34962, views);
      accessors.push_back({{"bufferView", v}, {"componentType", 5126}, {"count", nv}, {"type", "VEC2"}});
      attributes["TEXCOORD_0"] = accessors.size() - 1;
    }
    if (mesh.has_colors()) {
      std::vector<glm::vec4> c(nv);
      for (std::size_t i = 0; i < nv; ++i) c[i] = glm::clamp(mesh.colors[i], 0.0f, 1.0f);
      v = buf.add_view(c.data(), nv * 16, 34962, views);
      accessors.push_back({{"bufferView", v}, {"componentType", 5126}, {"count", nv}, {"type", "VEC4"}});
      attributes["COLOR_0"] = accessors.size() - 1;
    }
  }

  // One primitive per material, in first-use order.
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_material;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t m = mesh.has_face_materials() ? mesh.face_material[f] : kNoMaterial;
    auto& idx = by_material[m];
    for (int k = 0; k < 3; ++k) idx.push_back(mesh.faces[f][k]);
  }
  json primitives = json::array();
  for (const auto& [m, idx] : by_material) {
    const int v = buf.add_view(idx.data(), idx.size() * 4, 34963, views);
    accessors.push_back({{"bufferView", v}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}});
    json prim = {{"attributes", attributes}, {"indices", accessors.size() - 1}, {"mode", 4}};
    if (m != kNoMaterial) prim["material"] = m;
    primitives.push_back(prim);
  }

  json materials = json::array(), textures = json::array(), images = json::array();
  const std::filesystem::path out_dir = std::filesystem::absolute(path).parent_path();
  for (const Material& mat : mesh.materials) {
    json pbr = {{"baseColorFactor",
                 {glm::clamp(mat.base_color.r, 0.f, 1.f), glm::clamp(mat.base_color.g, 0.f, 1.f),
                  glm::clamp(mat.base_color.b, 0.f, 1.f), glm::clamp(mat.base_color.a, 0.f, 1.f)}},
                {"metallicFactor", glm::clamp(mat.metallic, 0.f, 1.f)},
                {"roughnessFactor", glm::clamp(mat.roughness, 0.f, 1.f)}};
    json image;
    if (!mat.texture_data.empty()) {
      const std::string mime = mat.texture_mime.empty() ? "image/png" : mat.texture_mime;
      if (binary) {
        image = {{"bufferView", buf.add_view(mat.texture_data.data(), mat.texture_data.size(), 0, views)},
                 {"mimeType", mime}};
      } else {
        image = {{"uri",
                  "data:" + mime + ";base64," + base64(std::string(mat.texture_data.begin(), mat.texture_data.end()))}};
      }
    } else if (!mat.texture_path.empty()) {
      std::error_code ec;
      std::filesystem::path rel = std::filesystem::relative(std::filesystem::absolute(mat.texture_path), out_dir, ec);
      image = {{"uri", ec || rel.empty() ? mat.texture_path : rel.generic_string()}};
    }
    if (!image.is_null()) {
      images.push_back(image);
      textures.push_back({{"source", images.size() - 1}});
      pbr["baseColorTexture"] = {{"index", textures.size() - 1}};
    }
    json jm = {{"pbrMetallicRoughness", pbr}};
    if (!mat.name.empty()) jm["name"] = mat.name;
    if (mat.base_color.a < 1.0f) jm["alphaMode"] = "BLEND";
    materials.push_back(jm);
  }

  json node = json::object();
  if (origin != glm::dvec3(0.0)) node["translation"] = {origin.x, origin.y, origin.z};
  if (!primitives.empty()) {
    doc["meshes"] = json::array({{{"primitives", primitives}}});
    node["mesh"] = 0;
  } else if (mesh.vertex_count() > 0) {
    diag.warn(path + ": the mesh has no faces; its vertices are not written");
  }
  doc["nodes"] = json::array({node});
  doc["scenes"] = json::array({{{"nodes", {0}}}});
  doc["scene"] = 0;
  if (!materials.empty()) doc["materials"] = materials;
  if (!textures.empty()) doc["textures"] = textures;
  if (!images.empty()) doc["images"] = images;
  if (!accessors.empty()) doc["accessors"] = accessors;
  if (!views.empty()) {
    doc["bufferViews"] = views;
    while (buf.bin().size() % 4) buf.bin().push_back('\0');
    json b = {{"byteLength", buf.bin().size()}};
    if (!binary) b["uri"] = "data:application/octet-stream;base64," + base64(buf.bin());
    doc["buffers"] = json::array({b});
  }

  std::string text = doc.dump();
  if (!binary) return text;
  while (text.size() % 4) text.push_back(' ');
  std::string& bin = buf.bin();
  const bool has_bin = doc.contains("buffers");
  const std::uint32_t total = static_cast<std::uint32_t>(12 + 8 + text.size() + (has_bin ? 8 + bin.size() : 0));
  std::string out;
  out.reserve(total);
  auto u32 = [&out](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out += "glTF";
  u32(2);
  u32(total);
  u32(static_cast<std::uint32_t>(text.size()));
  u32(0x4E4F534Au);
  out += text;
  if (has_bin) {
    u32(static_cast<std::uint32_t>(bin.size()));
    u32(0x004E4942u);
    out += bin;
  }
  return out;
}

}  // namespace meshprep::io
