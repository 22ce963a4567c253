#include "projector/scene/layout.h"

#include <cmath>
#include <filesystem>
#include <ostream>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "meshprep/error.h"
#include "meshprep/util/file.h"
#include "projector/scene/json_input.h"

namespace projector {

namespace fs = std::filesystem;
using nlohmann::json;

int Layout::find(const std::string& name) const {
  for (std::size_t i = 0; i < probes.size(); ++i)
    if (probes[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<Volume> Layout::viewing_region() const {
  if (!walk_volumes.empty()) return walk_volumes;
  if (probes.empty()) return {};
  Volume v;
  v.min = v.max = probes[0].position;
  for (const auto& p : probes) {
    v.min = glm::min(v.min, p.position);
    v.max = glm::max(v.max, p.position);
  }
  v.min -= glm::dvec3(0.5);
  v.max += glm::dvec3(0.5);
  return {v};
}

namespace {

/// The layout's fields, and its volumes.
class Parser : public JsonInput {
 public:
  using JsonInput::JsonInput;
  Volume volume(const json& j, const std::string& where, bool weighted) const {
    if (weighted)
      only_keys(j, where, {"min", "max", "weight"});
    else
      only_keys(j, where, {"min", "max"});
    if (!j.contains("min") || !j.contains("max")) fail(where, "needs min and max");
    Volume v;
    v.min = vec3(j["min"], where + ".min");
    v.max = vec3(j["max"], where + ".max");
    if (glm::any(glm::greaterThan(v.min, v.max))) fail(where, "min is above max");
    if (j.contains("weight")) v.weight = number(j["weight"], where + ".weight");
    return v;
  }
};

}  // namespace

Layout read_layout(const std::string& path) { return parse_layout(read_json_file(path), path); }

Layout parse_layout(const nlohmann::json& j, const std::string& path) {
  Parser p(path);
  p.only_keys(j, "layout", {"version", "probes", "global_probe", "fallback_color", "views", "walk_volumes"});
  if (!j.contains("version")) p.fail("layout", "missing 'version'");
  if (!j["version"].is_number_integer() || j["version"].get<long long>() != 1) p.fail("version", "must be 1");
  if (!j.contains("probes") || !j["probes"].is_array()) p.fail("probes", "missing or not an array");
  Layout l;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["probes"].size(); ++i) {
    const json& pj = j["probes"][i];
    const std::string where = "probes[" + std::to_string(i) + "]";
    p.only_keys(pj, where, {"name", "position", "weight", "color", "depth", "scene_depth", "volumes"});
    if (!pj.contains("name")) p.fail(where, "has no name");
    if (!pj.contains("position")) p.fail(where, "has no position");
    Probe pr;
    pr.name = p.string(pj["name"], where + ".name");
    if (pr.name.empty()) p.fail(where, "name is empty");
    if (!names.insert(pr.name).second) p.fail(where, "a second probe named '" + pr.name + "'");
    pr.position = p.vec3(pj["position"], where + ".position");
    if (pj.contains("weight")) pr.weight = p.number(pj["weight"], where + ".weight");
    if (pj.contains("color")) pr.color = p.resolve(p.string(pj["color"], where + ".color"));
    if (pj.contains("depth")) pr.depth = p.resolve(p.string(pj["depth"], where + ".depth"));
    if (pj.contains("scene_depth")) pr.scene_depth = p.resolve(p.string(pj["scene_depth"], where + ".scene_depth"));
    if (pj.contains("volumes")) {
      if (!pj["volumes"].is_array()) p.fail(where + ".volumes", "must be an array");
      for (std::size_t k = 0; k < pj["volumes"].size(); ++k)
        pr.volumes.push_back(p.volume(pj["volumes"][k], where + ".volumes[" + std::to_string(k) + "]", true));
    }
    l.probes.push_back(std::move(pr));
  }
  if (j.contains("global_probe")) {
    l.global_probe = p.string(j["global_probe"], "global_probe");
    if (l.find(l.global_probe) < 0) p.fail("global_probe", "no probe is named '" + l.global_probe + "'");
  }
  if (j.contains("fallback_color")) l.fallback_color = p.vec3(j["fallback_color"], "fallback_color");
  if (j.contains("views")) {
    if (!j["views"].is_array()) p.fail("views", "must be an array");
    for (std::size_t k = 0; k < j["views"].size(); ++k)
      l.views.push_back(p.vec3(j["views"][k], "views[" + std::to_string(k) + "]"));
  }
  if (j.contains("walk_volumes")) {
    if (!j["walk_volumes"].is_array()) p.fail("walk_volumes", "must be an array");
    for (std::size_t k = 0; k < j["walk_volumes"].size(); ++k)
      l.walk_volumes.push_back(p.volume(j["walk_volumes"][k], "walk_volumes[" + std::to_string(k) + "]", false));
  }
  return l;
}

Layout scaled_and_moved(const Layout& layout, double scale, const glm::dvec3& offset) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw std::invalid_argument("scale must be positive and finite, got " + std::to_string(scale));
  auto map = [&](const glm::dvec3& p) { return scale * p + offset; };
  auto map_volume = [&](Volume v) {
    v.min = map(v.min), v.max = map(v.max);
    return v;
  };
  Layout l = layout;
  for (Probe& p : l.probes) {
    p.position = map(p.position);
    p.depth.clear();
    p.scene_depth.clear();
    for (Volume& v : p.volumes) v = map_volume(v);
  }
  for (glm::dvec3& v : l.views) v = map(v);
  for (Volume& v : l.walk_volumes) v = map_volume(v);
  return l;
}

void write_layout(const std::string& path, const Layout& l) {
  meshprep::write_file_atomic(path, layout_json(l, fs::absolute(path).parent_path().string()).dump(2) + "\n");
}

nlohmann::json layout_json(const Layout& l, const std::string& base_dir) {
  const fs::path dir = base_dir.empty() ? fs::current_path() : fs::absolute(base_dir);
  auto rel = [&](const std::string& p) {
    if (p.empty()) return p;
    std::error_code ec;
    fs::path r = fs::relative(fs::absolute(p), dir, ec);
    return ec || r.empty() ? p : r.generic_string();
  };
  auto v3 = [](const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); };
  json j = {{"version", 1}, {"probes", json::array()}};
  for (const Probe& pr : l.probes) {
    json pj = {{"name", pr.name}, {"position", v3(pr.position)}, {"weight", pr.weight}};
    if (!pr.color.empty()) pj["color"] = rel(pr.color);
    if (!pr.depth.empty()) pj["depth"] = rel(pr.depth);
    if (!pr.scene_depth.empty()) pj["scene_depth"] = rel(pr.scene_depth);
    if (!pr.volumes.empty()) {
      pj["volumes"] = json::array();
      for (const Volume& v : pr.volumes)
        pj["volumes"].push_back({{"min", v3(v.min)}, {"max", v3(v.max)}, {"weight", v.weight}});
    }
    j["probes"].push_back(pj);
  }
  if (!l.global_probe.empty()) j["global_probe"] = l.global_probe;
  if (l.fallback_color) j["fallback_color"] = v3(*l.fallback_color);
  if (!l.views.empty()) {
    j["views"] = json::array();
    for (const auto& v : l.views) j["views"].push_back(v3(v));
  }
  if (!l.walk_volumes.empty()) {
    j["walk_volumes"] = json::array();
    for (const Volume& v : l.walk_volumes) j["walk_volumes"].push_back({{"min", v3(v.min)}, {"max", v3(v.max)}});
  }
  return j;
}

std::ostream& operator<<(std::ostream& os, const Volume& v) {
  return os << "Volume[" << meshprep::Xyz{v.min} << " .. " << meshprep::Xyz{v.max} << ", weight " << v.weight << "]";
}
std::ostream& operator<<(std::ostream& os, const Probe& p) {
  return os << "Probe[" << p.name << " at " << meshprep::Xyz{p.position} << ", weight " << p.weight << "]";
}
std::ostream& operator<<(std::ostream& os, const Layout& l) {
  return os << "Layout[" << l.probes.size() << " probes, " << l.views.size() << " views, " << l.walk_volumes.size()
            << " walk volumes]";
}

}  // namespace projector
