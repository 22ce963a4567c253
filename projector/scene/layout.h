// Probe layouts: the JSON file of CONTRACT.md ("Probe layout file").
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "meshprep/mesh.h"

namespace projector {

/// An axis-aligned box with a weight (influence volume of a probe).
struct Volume {
  glm::dvec3 min{0.0}, max{0.0};
  double weight = 1.0;
  bool contains(const glm::dvec3& p) const {
    return glm::all(glm::greaterThanEqual(p, min)) && glm::all(glm::lessThanEqual(p, max));
  }
};

struct Probe {
  std::string name;
  glm::dvec3 position{0.0};
  double weight = 1.0;  ///< default 1
  std::string color;    ///< 360 colour image, absolute or relative to the cwd (resolved at load); empty = none
  std::string depth;    ///< depth map, likewise; empty = none
  /// The depth of the scene the colour image was rendered from (the
  /// offline render's own), likewise; empty = none. Where it disagrees with
  /// the mesh's point, the image shows another surface there (renderer.h).
  std::string scene_depth;
  std::vector<Volume> volumes;
};

struct Layout {
  std::vector<Probe> probes;
  std::string global_probe;                  ///< empty = none
  std::optional<glm::dvec3> fallback_color;  ///< linear RGB
  std::vector<glm::dvec3> views;             ///< extra evaluation viewpoints
  std::vector<Volume> walk_volumes;          ///< where a viewer can be

  /// Index of the probe called `name`, or -1.
  int find(const std::string& name) const;
  /// The walk volumes, or the probes' bounding box grown by 0.5 m (contract).
  std::vector<Volume> viewing_region() const;
};

/// Reads and checks a layout (unknown fields, missing names or positions,
/// duplicate names, non-finite numbers and wrong types are InputErrors).
/// Image paths come back resolved against the layout's folder.
Layout read_layout(const std::string& path);

/// As read_layout, from JSON already parsed; `path` names it in errors and
/// relative image paths resolve against its folder.
Layout parse_layout(const nlohmann::json& j, const std::string& path);

/// Writes `layout` as JSON; image paths are written relative to the file's
/// folder where they are inside it.
void write_layout(const std::string& path, const Layout& layout);
/// The JSON write_layout writes, image paths relative to `base_dir` (empty:
/// the working directory) where they are inside it.
nlohmann::json layout_json(const Layout& layout, const std::string& base_dir);

/// The layout moved with its scene: every probe position, view and volume
/// mapped by p -> scale p + offset (scale > 0). Depth maps hold the old
/// scene's distances, so they are dropped (bake them again); colour images
/// are kept (a scene's look does not depend on its units).
Layout scaled_and_moved(const Layout& layout, double scale, const glm::dvec3& offset);

std::ostream& operator<<(std::ostream& os, const Volume& v);
std::ostream& operator<<(std::ostream& os, const Probe& p);
std::ostream& operator<<(std::ostream& os, const Layout& l);

}  // namespace projector
