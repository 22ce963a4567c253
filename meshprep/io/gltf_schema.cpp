// The JSON types of the glTF fields panoprep reads. tinygltf skips optional
// properties of the wrong type silently ("scene": "0" becomes scene 0);
// panoprep refuses them, since a file that says something else than what is
// loaded is a broken file.
#include <string>

#include <nlohmann/json.hpp>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"

namespace meshprep::io {

namespace {

using nlohmann::json;

class TypeCheck {
 public:
  explicit TypeCheck(const std::string& path) : path_(path) {}
  [[noreturn]] void fail(const std::string& where, const char* what) const {
    throw InputError(path_, "wrong JSON type: " + where + " must be " + what);
  }
  const json* field(const json& o, const char* key) const {
    auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
  }
  void index(const json& o, const char* key, const std::string& where, bool required = false) const {
    const json* v = field(o, key);
    const std::string name = where.empty() ? std::string(key) : where + "." + key;
    if (!v) {
      if (required) throw InputError(path_, name + " is required");
      return;
    }
    if (!v->is_number_integer() || v->get<long long>() < 0) fail(name, "a non-negative integer");
  }
  void numbers(const json& o, const char* key, const std::string& where, std::size_t n) const {
    const json* v = field(o, key);
    if (!v) return;
    if (!v->is_array() || v->size() != n) fail(where + "." + key, (std::to_string(n) + " numbers").c_str());
    for (const auto& x : *v)
      if (!x.is_number()) fail(where + "." + key, (std::to_string(n) + " numbers").c_str());
  }
  void indices(const json& o, const char* key, const std::string& where) const {
    const json* v = field(o, key);
    if (!v) return;
    if (!v->is_array()) fail(where + "." + key, "an array of indices");
    for (const auto& x : *v)
      if (!x.is_number_integer() || x.get<long long>() < 0) fail(where + "." + key, "an array of indices");
  }
  void string(const json& o, const char* key, const std::string& where) const {
    const json* v = field(o, key);
    if (v && !v->is_string()) fail(where + "." + key, "a string");
  }
  /// Calls fn(element, "name[i]") for each object of the array `key`.
  template <class Fn>
  void objects(const json& o, const char* key, Fn fn) const {
    const json* v = field(o, key);
    if (!v) return;
    if (!v->is_array()) fail(key, "an array");
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
      if (!(*v)[i].is_object()) fail(where, "an object");
      fn((*v)[i], where);
    }
  }

 private:
  const std::string& path_;
};

}  // namespace

void check_gltf_json(std::string_view text, const std::string& path) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw InputError(path, std::string("malformed glTF: not valid JSON: ") + e.what());
  }
  const TypeCheck t(path);
  if (!j.is_object()) t.fail("the document", "an object");
  const json* asset = t.field(j, "asset");
  if (!asset || !asset->is_object()) t.fail("asset", "an object");
  t.index(j, "scene", "");
  t.objects(j, "scenes", [&](const json& s, const std::string& w) { t.indices(s, "nodes", w); });
  t.objects(j, "nodes", [&](const json& n, const std::string& w) {
    t.index(n, "mesh", w);
    t.indices(n, "children", w);
    t.numbers(n, "matrix", w, 16);
    t.numbers(n, "translation", w, 3);
    t.numbers(n, "rotation", w, 4);
    t.numbers(n, "scale", w, 3);
  });
  t.objects(j, "meshes", [&](const json& m, const std::string& w) {
    if (!t.field(m, "primitives")) throw InputError(path, w + ".primitives is required");
    t.objects(m, "primitives", [&](const json& p, const std::string& pw) {
      const json* a = t.field(p, "attributes");
      if (!a || !a->is_object()) t.fail(w + "." + pw + ".attributes", "an object");
      for (auto it = a->begin(); it != a->end(); ++it)
        if (!it->is_number_integer() || it->get<long long>() < 0)
          t.fail(w + "." + pw + ".attributes." + it.key(), "an accessor index");
      t.index(p, "indices", w + "." + pw);
      t.index(p, "material", w + "." + pw);
      t.index(p, "mode", w + "." + pw);
    });
  });
  t.objects(j, "accessors", [&](const json& a, const std::string& w) {
    t.index(a, "bufferView", w);
    t.index(a, "byteOffset", w);
    t.index(a, "componentType", w, true);
    t.index(a, "count", w, true);
    t.string(a, "type", w);
    if (!t.field(a, "type")) throw InputError(path, w + ".type is required");
    if (const json* n = t.field(a, "normalized"); n && !n->is_boolean()) t.fail(w + ".normalized", "true or false");
  });
  t.objects(j, "bufferViews", [&](const json& v, const std::string& w) {
    t.index(v, "buffer", w, true);
    t.index(v, "byteOffset", w);
    t.index(v, "byteLength", w, true);
    t.index(v, "byteStride", w);
  });
  t.objects(j, "buffers", [&](const json& b, const std::string& w) {
    t.index(b, "byteLength", w, true);
    t.string(b, "uri", w);
  });
  t.objects(j, "materials", [&](const json& m, const std::string& w) {
    const json* pbr = t.field(m, "pbrMetallicRoughness");
    if (!pbr) return;
    if (!pbr->is_object()) t.fail(w + ".pbrMetallicRoughness", "an object");
    t.numbers(*pbr, "baseColorFactor", w + ".pbrMetallicRoughness", 4);
    if (const json* ti = t.field(*pbr, "baseColorTexture")) {
      if (!ti->is_object()) t.fail(w + ".pbrMetallicRoughness.baseColorTexture", "an object");
      t.index(*ti, "index", w + ".pbrMetallicRoughness.baseColorTexture", true);
      t.index(*ti, "texCoord", w + ".pbrMetallicRoughness.baseColorTexture");
    }
  });
  t.objects(j, "textures", [&](const json& x, const std::string& w) { t.index(x, "source", w); });
  t.objects(j, "images", [&](const json& x, const std::string& w) {
    t.string(x, "uri", w);
    t.string(x, "mimeType", w);
    t.index(x, "bufferView", w);
  });
}

}  // namespace meshprep::io
