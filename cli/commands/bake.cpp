// panoprep bake-depth and bake-reference
#include <cstdio>

#include "cli/command.h"
#include "cli/parse.h"
#include "meshprep/io/mesh_io.h"
#include "projector/pipeline/bake.h"

namespace panoprep::cli {

Command add_bake_depth_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, out_dir;
    projector::BakeDepthOptions bake;
    int res = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("bake-depth", "One depth map a probe (Euclidean distance, metres)");
  sub->add_option("MESH", o->mesh, "Mesh to bake")->required();
  sub->add_option("--layout", o->layout, "Probe layout (.json)")->required();
  sub->add_option("--out-dir", o->out_dir, "Folder for <probe>.exr|.png and layout.json")->required();
  sub->add_option("--res", o->res, "Lat-long width, or cube face size (default 2048 / 512)")
      ->check(CLI::Range(8, 32768));
  add_choice(sub, "--kind", o->bake.kind, "Map kind", projector::kDepthKindNames);
  add_choice(sub, "--encoding", o->bake.encoding, "Encoding", projector::kDepthEncodingNames);
  sub->add_flag("--scene-depth", o->bake.scene_depth,
                "MESH is the scene the colour images show (the dense mesh): the layout's scene_depth points at "
                "the maps, its depth maps are kept");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            projector::BakeDepthOptions opt = o->bake;
            opt.res = o->res > 0 ? o->res : projector::default_depth_res(opt.kind);
            if (opt.kind == projector::DepthKind::LatLong && opt.res % 2)
              throw UsageError("--res must be even for latlong");
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh);
            try {
              projector::bake_depth_maps(mesh, layout, o->out_dir, opt);
            } catch (const std::invalid_argument& e) {  // the encoding cannot hold the scene
              throw UsageError(e.what());
            }
            std::printf("%zu %s maps and layout.json in %s\n", layout.probes.size(),
                        opt.scene_depth ? "scene depth" : "depth", o->out_dir.c_str());
            return kOk;
          }};
}

Command add_bake_reference_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, out_dir;
    projector::BakeReferenceOptions bake;
    bool no_views = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("bake-reference", "360 colour images of a mesh at every probe and view");
  sub->add_option("MESH", o->mesh, "Mesh with its materials")->required();
  sub->add_option("--layout", o->layout, "Probe layout (.json)")->required();
  sub->add_option("--out-dir", o->out_dir, "Folder for <probe>.exr, views/view_<i>.exr and layout.json")->required();
  sub->add_option("--width", o->bake.width, "Image width (height is half)")
      ->capture_default_str()
      ->check(CLI::Range(16, 16384));
  sub->add_option("--spp", o->bake.shade.spp, "Samples per pixel along each axis")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  sub->add_option("--ao-rays", o->bake.shade.ao_rays, "Ambient-occlusion rays a sample")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  sub->add_flag("--no-views", o->no_views, "Only the probes");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            if (o->bake.width % 2) throw UsageError("--width must be even");
            o->bake.views = !o->no_views;
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh);
            projector::bake_references(mesh, layout, o->out_dir, o->bake);
            std::printf("%zu probe images%s and layout.json in %s\n", layout.probes.size(),
                        o->bake.views ? " (and view images)" : "", o->out_dir.c_str());
            return kOk;
          }};
}

}  // namespace panoprep::cli
