// The JSON types of the glTF fields panoprep reads. tinygltf skips optional
// properties of the wrong type silently ("scene": "0" becomes scene 0);
// panoprep refuses them, since a file that says something else than what is
// loaded is a broken file.
#include <algorithm>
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
  /// Calls fn(element, "name[i]") for each object of the array `key`;
  /// `parent` (the path of `o`) prefixes the names in messages.
  template <class Fn>
  void objects(const json& o, const char* key, Fn fn, const std::string& parent = "") const {
    const json* v = field(o, key);
    if (!v) return;
    const std::string prefix = parent.empty() ? "" : parent + ".";
    if (!v->is_array()) fail(prefix + key, "an array");
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
      if (!(*v)[i].is_object()) fail(prefix + where, "an object");
      fn((*v)[i], where);
    }
  }

 private:
  const std::string& path_;
};

/// The glTF 2.0 schema's types of the fields panoprep ignores: one of
/// another type is reported, not refused (what is loaded does not depend
/// on it).
class IgnoredFields {
 public:
  IgnoredFields(const std::string& path, Diagnostics& diag) : path_(path), diag_(diag) {}
  enum class Kind { String, Number, Index, Bool, Object, Numbers, Strings };

  void field(const json& o, const char* key, Kind kind, const std::string& where) const {
    auto it = o.find(key);
    if (it == o.end()) return;
    const std::string name = where.empty() ? std::string(key) : where + "." + key;
    const json& v = *it;
    auto all = [&](auto pred) { return v.is_array() && std::all_of(v.begin(), v.end(), pred); };
    switch (kind) {
      case Kind::String:
        if (!v.is_string()) warn(name, "a string");
        break;
      case Kind::Number:
        if (!v.is_number()) warn(name, "a number");
        break;
      case Kind::Index:
        if (!v.is_number_integer() || v.get<long long>() < 0) warn(name, "a non-negative integer");
        break;
      case Kind::Bool:
        if (!v.is_boolean()) warn(name, "true or false");
        break;
      case Kind::Object:
        if (!v.is_object()) warn(name, "an object");
        break;
      case Kind::Numbers:
        if (!all([](const json& x) { return x.is_number(); })) warn(name, "an array of numbers");
        break;
      case Kind::Strings:
        if (!all([](const json& x) { return x.is_string(); })) warn(name, "an array of strings");
        break;
    }
  }
  /// What every glTF object may have: a name, and extensions (an object of
  /// objects).
  void common(const json& o, const std::string& where) const {
    if (!o.is_object()) return;
    field(o, "name", Kind::String, where);
    auto ext = o.find("extensions");
    if (ext == o.end()) return;
    const std::string name = where.empty() ? std::string("extensions") : where + ".extensions";
    if (!ext->is_object()) return warn(name, "an object");
    for (auto it = ext->begin(); it != ext->end(); ++it)
      if (!it->is_object()) warn(name + "." + it.key(), "an object");
  }
  /// A texture reference (normalTexture, ...) at o[key].
  void texture_info(const json& o, const char* key, const char* factor, const std::string& where) const {
    auto it = o.find(key);
    if (it == o.end()) return;
    const std::string name = where + "." + key;
    if (!it->is_object()) return warn(name, "an object");
    common(*it, name);
    field(*it, "index", Kind::Index, name);
    field(*it, "texCoord", Kind::Index, name);
    if (factor) field(*it, factor, Kind::Number, name);
  }
  /// Calls fn(element, "key[i]") for each object of the array o[key].
  template <class Fn>
  void each(const json& o, const char* key, Fn fn) const {
    auto it = o.find(key);
    if (it == o.end() || !it->is_array()) return;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
      common((*it)[i], where);
      if ((*it)[i].is_object()) fn((*it)[i], where);
    }
  }

 private:
  void warn(const std::string& where, const char* what) const {
    diag_.warn(path_ + ": ignored field of the wrong JSON type: " + where + " must be " + what);
  }
  const std::string& path_;
  Diagnostics& diag_;
};

/// Warns of every field panoprep ignores whose type is not the schema's.
void check_ignored_fields(const json& j, const std::string& path, Diagnostics& diag) {
  using K = IgnoredFields::Kind;
  const IgnoredFields f(path, diag);
  f.common(j, "");
  f.field(j, "extensionsUsed", K::Strings, "");
  f.field(j, "extensionsRequired", K::Strings, "");
  for (const char* key : {"version", "generator", "minVersion", "copyright"})
    f.field(j["asset"], key, K::String, "asset");
  f.each(j, "scenes", [](const json&, const std::string&) {});
  f.each(j, "nodes", [&](const json& n, const std::string& w) {
    f.field(n, "camera", K::Index, w);
    f.field(n, "skin", K::Index, w);
    f.field(n, "weights", K::Numbers, w);
  });
  f.each(j, "meshes", [&](const json& m, const std::string& w) {
    f.field(m, "weights", K::Numbers, w);
    if (m.contains("primitives") && m["primitives"].is_array())
      for (std::size_t i = 0; i < m["primitives"].size(); ++i)
        f.common(m["primitives"][i], w + ".primitives[" + std::to_string(i) + "]");
  });
  f.each(j, "accessors", [&](const json& a, const std::string& w) {
    f.field(a, "min", K::Numbers, w);
    f.field(a, "max", K::Numbers, w);
    f.field(a, "sparse", K::Object, w);
  });
  f.each(j, "bufferViews", [&](const json& v, const std::string& w) { f.field(v, "target", K::Index, w); });
  f.each(j, "buffers", [](const json&, const std::string&) {});
  f.each(j, "materials", [&](const json& m, const std::string& w) {
    f.field(m, "emissiveFactor", K::Numbers, w);
    f.field(m, "alphaMode", K::String, w);
    f.field(m, "alphaCutoff", K::Number, w);
    f.field(m, "doubleSided", K::Bool, w);
    f.texture_info(m, "normalTexture", "scale", w);
    f.texture_info(m, "occlusionTexture", "strength", w);
    f.texture_info(m, "emissiveTexture", nullptr, w);
    if (auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end() && pbr->is_object()) {
      const std::string pw = w + ".pbrMetallicRoughness";
      f.common(*pbr, pw);
      f.field(*pbr, "metallicFactor", K::Number, pw);
      f.field(*pbr, "roughnessFactor", K::Number, pw);
      f.texture_info(*pbr, "metallicRoughnessTexture", nullptr, pw);
      if (auto b = pbr->find("baseColorTexture"); b != pbr->end() && b->is_object())
        f.common(*b, pw + ".baseColorTexture");
    }
  });
  f.each(j, "textures", [&](const json& t, const std::string& w) { f.field(t, "sampler", K::Index, w); });
  f.each(j, "images", [](const json&, const std::string&) {});
  f.each(j, "samplers", [&](const json& s, const std::string& w) {
    for (const char* key : {"magFilter", "minFilter", "wrapS", "wrapT"}) f.field(s, key, K::Index, w);
  });
  for (const char* key : {"cameras", "animations", "skins"}) f.each(j, key, [](const json&, const std::string&) {});
}

}  // namespace

void check_gltf_json(std::string_view text, const std::string& path, Diagnostics& diag) {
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
    t.objects(
        m, "primitives",
        [&](const json& p, const std::string& pw) {
          const json* a = t.field(p, "attributes");
          if (!a || !a->is_object()) t.fail(w + "." + pw + ".attributes", "an object");
          for (auto it = a->begin(); it != a->end(); ++it)
            if (!it->is_number_integer() || it->get<long long>() < 0)
              t.fail(w + "." + pw + ".attributes." + it.key(), "an accessor index");
          t.index(p, "indices", w + "." + pw);
          t.index(p, "material", w + "." + pw);
          t.index(p, "mode", w + "." + pw);
        },
        w);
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
  check_ignored_fields(j, path, diag);
}

}  // namespace meshprep::io
