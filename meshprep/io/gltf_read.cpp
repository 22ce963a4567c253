// glTF 2.0 (.gltf and .glb) through tinygltf. Everything tinygltf leaves
// unchecked (index ranges, accessor bounds, node cycles) is checked here, so
// that any file either loads whole or names its problem.
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"

namespace meshprep::io {

namespace {

// Images stay encoded: panoprep decodes textures only where it samples them.
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                  int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

/// More faces than this from one file is taken as a malformed (e.g. a
/// deliberately exploding instance graph) file rather than a scene.
constexpr std::uint64_t kMaxFaces = 1ull << 31;

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& m, const std::string& path, Diagnostics& diag) : m_(m), path_(path), diag_(diag) {}

  Mesh run() {
    read_materials();
    std::vector<int> roots;
    if (m_.scenes.empty()) {
      // No scene: every node that is nobody's child is a root.
      std::vector<char> is_child(m_.nodes.size(), 0);
      for (std::size_t i = 0; i < m_.nodes.size(); ++i)
        for (int c : m_.nodes[i].children)
          if (c >= 0 && static_cast<std::size_t>(c) < m_.nodes.size()) is_child[c] = 1;
      for (std::size_t i = 0; i < m_.nodes.size(); ++i)
        if (!is_child[i]) roots.push_back(static_cast<int>(i));
      if (!m_.nodes.empty()) diag_.warn(path_ + ": no scene; using every root node");
    } else {
      int s = m_.defaultScene < 0 ? 0 : m_.defaultScene;
      if (static_cast<std::size_t>(s) >= m_.scenes.size())
        fail("'scene' is " + std::to_string(m_.defaultScene) + " but there are " + std::to_string(m_.scenes.size()) +
             " scenes");
      roots = m_.scenes[s].nodes;
    }
    on_stack_.assign(m_.nodes.size(), 0);
    for (int r : roots) visit(r, glm::dmat4(1.0), 0);
    if (skipped_points_lines_)
      diag_.warn(path_ + ": skipped " + std::to_string(skipped_points_lines_) + " point/line primitive(s)");
    out_.materials = std::move(materials_);
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, what); }

  void read_materials() {
    materials_.reserve(m_.materials.size());
    for (std::size_t i = 0; i < m_.materials.size(); ++i) {
      const auto& gm = m_.materials[i];
      Material mat;
      mat.name = gm.name;
      mat.metallic = static_cast<float>(gm.pbrMetallicRoughness.metallicFactor);
      mat.roughness = static_cast<float>(gm.pbrMetallicRoughness.roughnessFactor);
      const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
      if (f.size() == 4) mat.base_color = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
      const auto& ti = gm.pbrMetallicRoughness.baseColorTexture;
      if (ti.index >= 0) {
        if (static_cast<std::size_t>(ti.index) >= m_.textures.size())
          fail("material " + std::to_string(i) + " uses texture " + std::to_string(ti.index) + " of " +
               std::to_string(m_.textures.size()));
        if (ti.extensions.count("KHR_texture_transform"))
          diag_.warn(path_ + ": material " + std::to_string(i) + ": KHR_texture_transform ignored");
        if (ti.texCoord != 0)
          diag_.warn(path_ + ": material " + std::to_string(i) + ": base colour texture uses TEXCOORD_" +
                     std::to_string(ti.texCoord) + "; panoprep samples TEXCOORD_0");
        const int src = m_.textures[ti.index].source;
        if (src >= 0) {
          if (static_cast<std::size_t>(src) >= m_.images.size())
            fail("texture " + std::to_string(ti.index) + " uses image " + std::to_string(src) + " of " +
                 std::to_string(m_.images.size()));
          const auto& img = m_.images[src];
          if (!img.image.empty()) {
            mat.texture_data = img.image;
            mat.texture_mime = img.mimeType;
          } else if (!img.uri.empty()) {
            const std::string decoded = tinygltf::dlib::urldecode(img.uri);
            mat.texture_path = (std::filesystem::path(path_).parent_path() / decoded).string();
            std::error_code ec;
            if (!std::filesystem::exists(mat.texture_path, ec))
              diag_.warn(path_ + ": texture image '" + img.uri + "' not found");
          }
        }
      }
      materials_.push_back(std::move(mat));
    }
  }

  glm::dmat4 local_transform(const tinygltf::Node& n, int index) const {
    auto finite = [](const std::vector<double>& v) {
      for (double x : v)
        if (!std::isfinite(x)) return false;
      return true;
    };
    const std::string where = "node " + std::to_string(index);
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16 || !finite(n.matrix)) fail(where + ": matrix must be 16 finite numbers");
      return glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (!n.translation.empty()) {
      if (n.translation.size() != 3 || !finite(n.translation)) fail(where + ": translation must be 3 finite numbers");
      t[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
    }
    if (!n.rotation.empty()) {
      if (n.rotation.size() != 4 || !finite(n.rotation)) fail(where + ": rotation must be 4 finite numbers");
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF stores x, y, z, w
      const double len = glm::length(q);
      if (len > 0) q /= len;
      r = glm::mat4_cast(q);
    }
    if (!n.scale.empty()) {
      if (n.scale.size() != 3 || !finite(n.scale)) fail(where + ": scale must be 3 finite numbers");
      s = glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return t * r * s;
  }

  void visit(int index, const glm::dmat4& parent, int depth) {
    if (index < 0 || static_cast<std::size_t>(index) >= m_.nodes.size())
      fail("node " + std::to_string(index) + " does not exist (" + std::to_string(m_.nodes.size()) + " nodes)");
    if (on_stack_[index]) fail("node cycle through node " + std::to_string(index));
    const auto& n = m_.nodes[index];
    const glm::dmat4 xf = parent * local_transform(n, index);
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= m_.meshes.size())
        fail("node " + std::to_string(index) + " uses mesh " + std::to_string(n.mesh) + " of " +
             std::to_string(m_.meshes.size()));
      add_mesh(n.mesh, xf);
    }
    on_stack_[index] = 1;
    for (int c : n.children) visit(c, xf, depth + 1);
    on_stack_[index] = 0;
  }

  /// A bounds-checked view of an accessor's elements.
  struct View {
    const unsigned char* base = nullptr;
    std::size_t stride = 0, count = 0;
    int comp = 0, ncomp = 0;
    bool normalized = false;
    double get(std::size_t i, int c) const {
      const unsigned char* p = base + i * stride;
      switch (comp) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float v;
          std::memcpy(&v, p + 4 * c, 4);
          return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
          double v = p[c];
          return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
          double v = static_cast<std::int8_t>(p[c]);
          return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t v;
          std::memcpy(&v, p + 2 * c, 2);
          return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          std::int16_t v;
          std::memcpy(&v, p + 2 * c, 2);
          return normalized ? std::max(v / 32767.0, -1.0) : double(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          std::uint32_t v;
          std::memcpy(&v, p + 4 * c, 4);
          return v;
        }
      }
      return 0.0;
    }
  };

  View view(int accessor, const std::string& what, std::initializer_list<int> types) const {
    if (accessor < 0 || static_cast<std::size_t>(accessor) >= m_.accessors.size())
      fail(what + ": accessor " + std::to_string(accessor) + " does not exist");
    const auto& a = m_.accessors[accessor];
    const std::string where = what + " (accessor " + std::to_string(accessor) + ")";
    if (a.sparse.isSparse) fail(where + ": sparse accessors are not supported");
    bool type_ok = false;
    for (int t : types) type_ok = type_ok || a.type == t;
    if (!type_ok) fail(where + ": unexpected accessor type " + std::to_string(a.type));
    View v;
    v.comp = a.componentType;
    v.ncomp = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    v.normalized = a.normalized;
    v.count = a.count;
    const int csize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    if (csize <= 0 || v.ncomp <= 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
      fail(where + ": bad component type " + std::to_string(a.componentType));
    if (a.count == 0) return v;
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m_.bufferViews.size())
      fail(where + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
    const auto& bv = m_.bufferViews[a.bufferView];
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m_.buffers.size())
      fail(where + ": buffer " + std::to_string(bv.buffer) + " does not exist");
    const auto& buf = m_.buffers[bv.buffer].data;
    const std::size_t elem = std::size_t(csize) * std::size_t(v.ncomp);
    v.stride = bv.byteStride ? bv.byteStride : elem;
    if (v.stride < elem) fail(where + ": byteStride " + std::to_string(bv.byteStride) + " is smaller than an element");
    // All in 64 bits: count * stride cannot overflow for counts a file can claim.
    const std::uint64_t need = std::uint64_t(a.byteOffset) + (std::uint64_t(a.count) - 1) * v.stride + elem;
    if (std::uint64_t(bv.byteOffset) + bv.byteLength > buf.size())
      fail(where + ": bufferView " + std::to_string(a.bufferView) + " runs past the end of its buffer (" +
           std::to_string(bv.byteOffset + bv.byteLength) + " > " + std::to_string(buf.size()) + " bytes)");
    if (need > bv.byteLength)
      fail(where + ": " + std::to_string(a.count) + " elements run past the end of bufferView " +
           std::to_string(a.bufferView));
    v.base = buf.data() + bv.byteOffset + a.byteOffset;
    return v;
  }

  void add_mesh(int mesh_index, const glm::dmat4& xf) {
    const auto& gm = m_.meshes[mesh_index];
    // Primitives that share their vertex accessors (one per material, as
    // exporters write them) share their vertices here too.
    std::map<std::array<int, 4>, std::uint32_t> shared_base;
    const bool flip = glm::determinant(glm::dmat3(xf)) < 0.0;
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const auto& prim = gm.primitives[pi];
      const std::string where = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(pi);
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
          mode == TINYGLTF_MODE_LINE_STRIP) {
        ++skipped_points_lines_;
        continue;
      }
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
        fail(where + ": unknown primitive mode " + std::to_string(mode));
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) fail(where + ": no POSITION attribute");

      auto accessor_of = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      const std::array<int, 4> key = {pos_it->second, accessor_of("NORMAL"), accessor_of("TEXCOORD_0"),
                                      accessor_of("COLOR_0")};
      auto known = shared_base.find(key);
      Mesh part;
      const View pv = view(pos_it->second, where + " POSITION", {TINYGLTF_TYPE_VEC3});
      if (known == shared_base.end()) part.positions.resize(pv.count);
      for (std::size_t i = 0; i < part.positions.size(); ++i) {
        glm::dvec3 p(pv.get(i, 0), pv.get(i, 1), pv.get(i, 2));
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          fail(where + ": POSITION " + std::to_string(i) + " is not finite");
        part.positions[i] = p;
      }
      auto attr = [&](const char* name, std::initializer_list<int> types, auto&& store) {
        auto it = prim.attributes.find(name);
        if (it == prim.attributes.end()) return;
        const View v = view(it->second, where + " " + name, types);
        if (v.count != pv.count)
          fail(where + ": " + name + " has " + std::to_string(v.count) + " elements, POSITION " +
               std::to_string(pv.count));
        if (known == shared_base.end()) store(v);
      };
      attr("NORMAL", {TINYGLTF_TYPE_VEC3}, [&](const View& v) {
        part.normals.resize(v.count);
        for (std::size_t i = 0; i < v.count; ++i) part.normals[i] = glm::vec3(v.get(i, 0), v.get(i, 1), v.get(i, 2));
      });
      attr("TEXCOORD_0", {TINYGLTF_TYPE_VEC2}, [&](const View& v) {
        part.uv0.resize(v.count);
        for (std::size_t i = 0; i < v.count; ++i) part.uv0[i] = glm::vec2(v.get(i, 0), v.get(i, 1));
      });
      attr("COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, [&](const View& v) {
        part.colors.resize(v.count);
        for (std::size_t i = 0; i < v.count; ++i)
          part.colors[i] = glm::vec4(v.get(i, 0), v.get(i, 1), v.get(i, 2), v.ncomp == 4 ? v.get(i, 3) : 1.0);
      });

      std::vector<std::uint32_t> idx;
      if (prim.indices >= 0) {
        const View iv = view(prim.indices, where + " indices", {TINYGLTF_TYPE_SCALAR});
        if (iv.comp != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && iv.comp != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            iv.comp != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
          fail(where + ": indices must be unsigned integers");
        idx.resize(iv.count);
        for (std::size_t i = 0; i < iv.count; ++i) {
          const double x = iv.get(i, 0);
          if (x >= static_cast<double>(pv.count))
            fail(where + ": index " + std::to_string(static_cast<std::uint64_t>(x)) + " at " + std::to_string(i) +
                 " is out of range (" + std::to_string(pv.count) + " vertices)");
          idx[i] = static_cast<std::uint32_t>(x);
        }
      } else {
        idx.resize(pv.count);
        for (std::size_t i = 0; i < pv.count; ++i) idx[i] = static_cast<std::uint32_t>(i);
      }
      std::vector<glm::uvec3> tris;
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3)
          diag_.warn(path_ + ": " + where + ": " + std::to_string(idx.size() % 3) + " trailing index(es) ignored");
        for (std::size_t i = 0; i + 2 < idx.size(); i += 3) tris.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < idx.size(); ++i) {
          if (i % 2 == 0)
            tris.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
          else
            tris.emplace_back(idx[i + 1], idx[i], idx[i + 2]);
        }
      } else {
        for (std::size_t i = 1; i + 1 < idx.size(); ++i) tris.emplace_back(idx[0], idx[i], idx[i + 1]);
      }
      if (prim.material >= 0 && static_cast<std::size_t>(prim.material) >= m_.materials.size())
        fail(where + ": material " + std::to_string(prim.material) + " does not exist");
      if (out_.faces.size() + tris.size() > kMaxFaces || out_.positions.size() + part.positions.size() > kMaxFaces)
        fail("the scene instances more than " + std::to_string(kMaxFaces) + " faces or vertices");

      std::uint32_t base;
      if (known != shared_base.end()) {
        base = known->second;
      } else {
        base = static_cast<std::uint32_t>(out_.positions.size());
        // out_ holds no materials until the end and part no faces: append()
        // only adds (transformed) vertices and attributes.
        out_.append(part, xf, 0);
        shared_base.emplace(key, base);
      }
      const bool any_material = prim.material >= 0 || out_.has_face_materials();
      if (any_material) out_.face_material.resize(out_.faces.size(), kNoMaterial);
      for (glm::uvec3 t : tris) {
        t += glm::uvec3(base);
        if (flip) std::swap(t.y, t.z);  // a mirroring transform keeps faces front-facing
        out_.face_source.push_back(static_cast<std::uint32_t>(out_.faces.size()));
        out_.faces.push_back(t);
        if (any_material) out_.face_material.push_back(prim.material >= 0 ? std::uint32_t(prim.material) : kNoMaterial);
      }
    }
  }

  const tinygltf::Model& m_;
  const std::string& path_;
  Diagnostics& diag_;
  Mesh out_;
  std::vector<Material> materials_;
  std::vector<char> on_stack_;
  std::size_t skipped_points_lines_ = 0;
};

/// GLB container checks tinygltf does not fully make (lengths vs file size).
/// Returns the JSON chunk.
std::string_view check_glb_container(std::string_view b, const std::string& path) {
  if (b.size() < 20)
    throw InputError(path, "file is truncated (" + std::to_string(b.size()) + " bytes, a GLB needs 20)");
  if (std::memcmp(b.data(), "glTF", 4) != 0) throw InputError(path, "not a GLB file (no 'glTF' magic)");
  std::uint32_t version, length, chunk_len, chunk_type;
  std::memcpy(&version, b.data() + 4, 4);
  std::memcpy(&length, b.data() + 8, 4);
  if (version != 2) throw InputError(path, "GLB version " + std::to_string(version) + " (only 2 is supported)");
  if (length > b.size())
    throw InputError(path, "file is truncated (header says " + std::to_string(length) + " bytes, file has " +
                               std::to_string(b.size()) + ")");
  std::uint64_t off = 12;
  int chunk = 0;
  std::string_view json_chunk;
  while (off + 8 <= length) {
    std::memcpy(&chunk_len, b.data() + off, 4);
    std::memcpy(&chunk_type, b.data() + off + 4, 4);
    if (off + 8 + std::uint64_t(chunk_len) > length)
      throw InputError(path, "GLB chunk " + std::to_string(chunk) + " runs past the end of the file");
    if (chunk == 0 && chunk_type != 0x4E4F534Au) throw InputError(path, "GLB first chunk is not JSON");
    if (chunk == 0) json_chunk = b.substr(off + 8, chunk_len);
    off += 8 + std::uint64_t(chunk_len);
    ++chunk;
  }
  if (chunk == 0) throw InputError(path, "GLB has no JSON chunk");
  return json_chunk;
}

}  // namespace

Mesh read_gltf(std::string_view bytes, bool binary, const std::string& path, Diagnostics& diag) {
  if (bytes.size() > 0xffffffffu) throw InputError(path, "file larger than 4 GiB");
  check_gltf_json(binary ? check_glb_container(bytes, path) : bytes, path, diag);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  bool ok;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned int>(bytes.size()), base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                             base_dir);
  } catch (const std::exception& e) {
    // nlohmann::json throws on some wrong JSON types tinygltf does not test.
    throw InputError(path, std::string("malformed glTF: ") + e.what());
  }
  auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (auto& c : s)
      if (c == '\n') c = ';';
    return s;
  };
  if (!ok) throw InputError(path, "malformed glTF: " + (err.empty() ? std::string("tinygltf refused it") : trim(err)));
  if (!warn.empty()) diag.warn(path + ": " + trim(warn));
  return GltfReader(model, path, diag).run();
}

}  // namespace meshprep::io
