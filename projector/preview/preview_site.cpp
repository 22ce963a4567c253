#include "projector/preview/preview_site.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "projector/image/image.h"
#include "projector/preview/site_files.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/scene/layout.h"

namespace projector {

namespace fs = std::filesystem;
using nlohmann::json;

std::ostream& operator<<(std::ostream& os, const PreviewSite& s) {
  return os << "PreviewSite[" << s.index << ", " << s.probes << " probes, colour " << s.color_width << " x "
            << s.color_height << ", depth " << s.depth_kind << " " << s.depth_width << " x " << s.depth_height << ", "
            << (s.color_bytes + s.depth_bytes) / (1024.0 * 1024.0) << " MB of textures]";
}

namespace {

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

/// The encoding's relative error as the shader takes it (depth_map.h
/// encoding_error).
void relative_error(const DepthMap& m, json& probe) {
  const EncodingError e = encoding_error(m);
  probe["relative_error"] = e.constant;
  probe["relative_error_over_distance"] = e.over_distance;
}

/// The depth map a probe's visibility uses: its file, or baked from the mesh.
DepthMap probe_depth(const Probe& p, const RayScene& scene, int res) {
  if (!p.depth.empty()) return read_depth_map(p.depth);
  return encode_decode(bake_depth(scene, p.position, DepthKind::LatLong, res), DepthEncoding::F32);
}

/// The probe's scene depth map looked up at each texel of `grid` (the
/// depth maps' kind and size, as the page holds them), -1 where it has none.
std::vector<float> scene_depth_on_grid(const Probe& p, const DepthMap& grid) {
  std::vector<float> out(grid.distance.size(), -1.0f);
  if (p.scene_depth.empty()) return out;
  const DepthMap scene_depth = read_depth_map(p.scene_depth);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      out[std::size_t(y) * grid.width + x] = scene_depth.lookup(glm::vec3(glm::normalize(grid.texel_direction(x, y))));
  return out;
}

std::string float_bytes(const std::vector<float>& v) {
  std::string b(v.size() * sizeof(float), '\0');
  std::memcpy(b.data(), v.data(), b.size());  // little-endian on every target panoprep builds for
  return b;
}

/// The site written into `dir` as it is (write_preview stages it).
PreviewSite write_site(const std::string& mesh_path, const std::string& layout_path, const std::string& dir,
                       const PreviewOptions& opt);

/// Each top-level entry of `from` moved into `to` (created), replacing an
/// entry of the same name; other entries of `to` stay.
void move_entries(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const fs::path target = to / e.path().filename();
    fs::remove_all(target);
    fs::rename(e.path(), target);
  }
  fs::remove_all(from);
}

}  // namespace

PreviewSite write_preview(const std::string& mesh_path, const std::string& layout_path, const std::string& dir,
                          const PreviewOptions& opt) {
  // Staged beside `dir` and moved in on success: bad input leaves nothing.
  fs::path final_dir = fs::absolute(dir).lexically_normal();
  if (!final_dir.has_filename()) final_dir = final_dir.parent_path();  // a trailing separator, or "."'s
  const fs::path staging = final_dir.parent_path() / ("." + final_dir.filename().string() + ".partial");
  fs::remove_all(staging);
  try {
    PreviewSite site = write_site(mesh_path, layout_path, staging.string(), opt);
    move_entries(staging, final_dir);
    site.index = (fs::path(dir) / "index.html").string();
    return site;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
}

namespace {

PreviewSite write_site(const std::string& mesh_path, const std::string& layout_path, const std::string& dir,
                       const PreviewOptions& opt) {
  const meshprep::Mesh mesh = meshprep::read_mesh(mesh_path);
  const Layout layout = read_layout(layout_path);
  if (layout.probes.empty()) throw meshprep::InputError(layout_path, "no probes to preview");
  const meshprep::Box3 box = mesh.bounds();
  const fs::path out(dir);
  fs::create_directories(out / "probes");
  fs::create_directories(out / "depth");
  fs::create_directories(out / "shaders");
  PreviewSite site;
  site.index = (out / "index.html").string();
  site.probes = layout.probes.size();

  json j = {{"version", 1},
            {"origin", vec(box.center())},
            {"diagonal", box.diagonal()},
            {"mesh", "mesh.glb"},
            {"bias",
             {{"distance", opt.bias.distance},
              {"slope", opt.bias.slope},
              {"relative", opt.bias.relative},
              {"max_slope_tan", opt.bias.max_slope_tan}}},
            {"score",
             {{"resolution", opt.score.resolution},
              {"closer", opt.score.closer},
              {"angle", opt.score.angle},
              {"incidence", opt.score.incidence},
              {"outside_volume", opt.score.outside_volume}}},
            {"agreement", {{"agree", opt.agreement.agree}, {"detail", opt.agreement.detail}}}};
  meshprep::write_mesh(mesh, (out / "mesh.glb").string());
  if (!opt.dense.empty()) {
    meshprep::write_mesh(meshprep::read_mesh(opt.dense), (out / "dense.glb").string());
    j["dense"] = "dense.glb";
  }

  const RayScene scene(mesh);
  json probes = json::array();
  const DepthMap* first_depth = nullptr;
  std::vector<DepthMap> depths;
  depths.reserve(layout.probes.size());
  const bool any_scene_depth =
      std::any_of(layout.probes.begin(), layout.probes.end(), [](const Probe& p) { return !p.scene_depth.empty(); });
  if (any_scene_depth) fs::create_directories(out / "scene_depth");
  for (std::size_t i = 0; i < layout.probes.size(); ++i) {
    const Probe& p = layout.probes[i];
    if (p.color.empty()) throw meshprep::InputError(layout_path, "probe " + p.name + " has no colour image to preview");
    const Image im = read_image(p.color);
    if (i == 0) site.color_width = im.width, site.color_height = im.height;
    if (im.width != site.color_width || im.height != site.color_height)
      throw meshprep::InputError(p.color, "is " + std::to_string(im.width) + " x " + std::to_string(im.height) +
                                              ", not the first probe's " + std::to_string(site.color_width) + " x " +
                                              std::to_string(site.color_height) + " (one size for all probes)");
    const std::string color = "probes/" + std::to_string(i) + ".png", depth = "depth/" + std::to_string(i) + ".f32";
    write_image((out / color).string(), rgb_only(im));
    depths.push_back(probe_depth(p, scene, opt.depth_res));
    const DepthMap& d = depths.back();
    if (!first_depth) first_depth = &d;
    if (d.kind != first_depth->kind || d.width != first_depth->width || d.height != first_depth->height)
      throw meshprep::InputError(p.depth.empty() ? layout_path : p.depth,
                                 "probe " + p.name + "'s depth map differs in kind or size from the first probe's");
    meshprep::write_file_atomic((out / depth).string(), float_bytes(d.distance));
    const std::string scene_depth = "scene_depth/" + std::to_string(i) + ".f32";
    if (any_scene_depth)
      meshprep::write_file_atomic((out / scene_depth).string(), float_bytes(scene_depth_on_grid(p, d)));
    json volumes = json::array();
    for (const Volume& v : p.volumes)
      volumes.push_back({{"min", vec(v.min)}, {"max", vec(v.max)}, {"weight", v.weight}});
    json pj = {{"name", p.name},
               {"position", vec(p.position)},
               {"weight", p.weight},
               {"volumes", volumes},
               {"color", color},
               {"depth", depth},
               {"encoding", to_string(d.encoding)}};
    if (any_scene_depth) pj["scene_depth"] = scene_depth;
    relative_error(d, pj);
    probes.push_back(pj);
  }
  j["probes"] = probes;
  site.depth_kind = to_string(first_depth->kind);
  site.depth_width = first_depth->width;
  site.depth_height = first_depth->height;
  j["depth"] = {
      {"kind", site.depth_kind}, {"width", site.depth_width}, {"height", site.depth_height}, {"res", first_depth->res}};
  j["color"] = {{"width", site.color_width}, {"height", site.color_height}};
  j["scene_depth"] = any_scene_depth;
  j["other_surface"] = {{"cost", opt.score.other_surface}, {"tolerance", opt.score.other_surface_tolerance}};
  j["global_probe"] = layout.global_probe.empty() ? -1 : layout.find(layout.global_probe);
  j["fallback_color"] = layout.fallback_color ? vec(*layout.fallback_color) : json(nullptr);
  json views = json::array(), walk = json::array();
  for (const glm::dvec3& v : layout.views) views.push_back(vec(v));
  for (const Volume& v : layout.walk_volumes) walk.push_back({{"min", vec(v.min)}, {"max", vec(v.max)}});
  j["views"] = views;
  j["walk_volumes"] = walk;
  // RGBA8 with a full mip chain (4/3), R32F without (twice with scene depth).
  site.color_bytes = std::size_t(site.color_width) * site.color_height * 4 * 4 / 3 * site.probes;
  site.depth_bytes = std::size_t(site.depth_width) * site.depth_height * 4 * site.probes * (any_scene_depth ? 2 : 1);
  j["texture_bytes"] = {{"color", site.color_bytes}, {"depth", site.depth_bytes}};

  for (const SiteFile& f : site_files()) {
    fs::create_directories((out / f.path).parent_path());
    meshprep::write_file_atomic((out / f.path).string(), f.text);
  }
  meshprep::write_file_atomic((out / "site.json").string(), j.dump(1) + "\n");
  return site;
}

}  // namespace

}  // namespace projector
