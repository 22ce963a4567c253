#include "projector/pipeline/bake.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "meshprep/util/log.h"
#include "meshprep/util/progress.h"
#include "projector/render/materials.h"

namespace projector {

namespace fs = std::filesystem;

Layout bake_depth_maps(const meshprep::Mesh& mesh, const Layout& layout, const std::string& out_dir,
                       const BakeDepthOptions& opt) {
  const RayScene scene(mesh);
  Layout out = layout;
  meshprep::Progress progress("depth maps", layout.probes.size());
  // Every map baked and checked before any is written: nothing half done.
  std::vector<DepthMap> maps;
  for (const Probe& p : out.probes) {
    maps.push_back(bake_depth(scene, p.position, opt.kind, opt.res));
    if (const std::string why = encoding_range_problem(maps.back(), opt.encoding); !why.empty())
      throw std::invalid_argument("probe " + p.name + ": " + why);
    progress.advance();
  }
  fs::create_directories(out_dir);
  for (std::size_t i = 0; i < out.probes.size(); ++i) {
    Probe& p = out.probes[i];
    const std::string path = (fs::path(out_dir) / (p.name + depth_file_extension(opt.encoding))).string();
    write_depth_map(path, maps[i], opt.encoding);
    (opt.scene_depth ? p.scene_depth : p.depth) = fs::absolute(path).string();
  }
  write_layout((fs::path(out_dir) / "layout.json").string(), out);
  return out;
}

std::string view_image_path(const std::string& out_dir, std::size_t i) {
  return (fs::path(out_dir) / "views" / ("view_" + std::to_string(i) + ".exr")).string();
}

Layout bake_references(const meshprep::Mesh& mesh, const Layout& layout, const std::string& out_dir,
                       const BakeReferenceOptions& opt) {
  fs::create_directories(out_dir);
  const RayScene scene(mesh);
  const MaterialSampler mats(mesh);
  Layout out = layout;
  Camera cam;
  cam.width = opt.width;
  meshprep::Progress progress("reference images", layout.probes.size() + (opt.views ? layout.views.size() : 0));
  for (Probe& p : out.probes) {
    cam.position = p.position;
    const std::string path = (fs::path(out_dir) / (p.name + ".exr")).string();
    write_image(path, rgb_only(render_shaded(scene, mats, cam, opt.shade)));
    p.color = fs::absolute(path).string();
    progress.advance();
  }
  if (opt.views) {
    fs::create_directories(fs::path(out_dir) / "views");
    for (std::size_t i = 0; i < layout.views.size(); ++i) {
      cam.position = layout.views[i];
      write_image(view_image_path(out_dir, i), rgb_only(render_shaded(scene, mats, cam, opt.shade)));
      progress.advance();
    }
  }
  write_layout((fs::path(out_dir) / "layout.json").string(), out);
  return out;
}

}  // namespace projector
