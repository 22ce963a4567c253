// Reading JSON inputs (layouts, art-drop manifests) with errors that name the
// file and the field: unknown keys, wrong types and non-finite numbers are
// input errors (exit 3), never silently ignored.
#pragma once

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "meshprep/error.h"
#include "meshprep/util/file.h"

namespace projector {

/// The JSON of file `path`; InputError when it cannot be read or parsed.
inline nlohmann::json read_json_file(const std::string& path) {
  const std::string text = meshprep::read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw meshprep::InputError(path, std::string("not valid JSON: ") + e.what());
  }
}

/// Checked reads of the fields of one JSON file; `where` names the field in
/// messages ("probes[2].position").
class JsonInput {
 public:
  explicit JsonInput(const std::string& path) : path_(path) {}
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw meshprep::InputError(path_, where + ": " + what);
  }
  /// `keys`: any range of names (strings or C strings).
  template <class Keys>
  void only_keys(const nlohmann::json& j, const std::string& where, const Keys& keys) const {
    if (!j.is_object()) fail(where, "must be an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (const auto& k : keys) known = known || it.key() == k;
      if (!known) fail(where, "unknown field '" + it.key() + "'");
    }
  }
  void only_keys(const nlohmann::json& j, const std::string& where, std::initializer_list<const char*> keys) const {
    only_keys<std::initializer_list<const char*>>(j, where, keys);
  }
  double number(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "must be finite");
    return v;
  }
  glm::dvec3 vec3(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != 3) fail(where, "must be an array of 3 numbers");
    return {number(j[0], where + "[0]"), number(j[1], where + "[1]"), number(j[2], where + "[2]")};
  }
  std::string string(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "must be a string");
    return j.get<std::string>();
  }
  /// A path relative to the file's folder (absolute paths as they are).
  std::string resolve(const std::string& p) const {
    if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
    return (std::filesystem::path(path_).parent_path() / p).lexically_normal().string();
  }

 private:
  const std::string& path_;
};

}  // namespace projector
