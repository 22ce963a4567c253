// panoprep render MESH --layout L (--at X,Y,Z | --probe NAME) -o OUT
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/parse.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "meshprep/util/timer.h"
#include "projector/render/renderer.h"

namespace panoprep::cli {

Command add_render_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, at, probe, out, camera = "equirect", exclude, report;
    int width = 2048, height = 0;
    double fov = 90, yaw = 0, pitch = 0, ipd = 0;
    projector::RendererOptions setup;
    projector::RenderOptions r;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("render", "The multiprobe projection of a mesh from one viewpoint");
  sub->add_option("MESH", o->mesh, "Mesh to draw (usually the simplified one)")->required();
  sub->add_option("--layout", o->layout, "Probe layout with colour images (and depth maps)")->required();
  auto* at = sub->add_option("--at", o->at, "Viewpoint X,Y,Z");
  auto* probe = sub->add_option("--probe", o->probe, "Render from this probe's position");
  at->excludes(probe);
  sub->add_option("-o,--output", o->out, "Image to write (.exr keeps linear colour and alpha)")->required();
  sub->add_option("--width", o->width, "Width in pixels")->capture_default_str()->check(CLI::Range(8, 16384));
  sub->add_option("--height", o->height, "Pinhole height (default width*9/16)")->check(CLI::Range(8, 16384));
  sub->add_option("--camera", o->camera, "equirect | pinhole")
      ->capture_default_str()
      ->check(CLI::IsMember({"equirect", "pinhole"}));
  sub->add_option("--fov", o->fov, "Pinhole vertical field of view, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 179.0));
  sub->add_option("--yaw", o->yaw, "Pinhole yaw, degrees (0: -Z, 90: +X)")->capture_default_str();
  sub->add_option("--pitch", o->pitch, "Pinhole pitch, degrees")->capture_default_str()->check(CLI::Range(-89.0, 89.0));
  sub->add_option("--ipd", o->ipd, "Stereo pair (over-under, left on top) with this eye distance, metres")
      ->check(CLI::Range(0.0, 1.0));
  add_choice(sub, "--mode", o->r.mode, "View mode", projector::kViewModeNames);
  add_choice(sub, "--visibility", o->setup.visibility, "Visibility through depth maps or by exact occlusion rays",
             projector::kVisibilityNames);
  sub->add_option("--exclude", o->exclude, "Probes to leave out: NAME,...");
  sub->add_option("--spp", o->r.spp, "Samples per pixel along each axis")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  sub->add_option("--blend", o->r.blend_k, "Blend the best K probes (1: the best alone)")
      ->capture_default_str()
      ->check(CLI::Range(1, 7));
  add_agreement_options(sub, o->r.agreement);
  add_reproject_option(sub, o->r.reproject);
  add_choice(sub, "--filter", o->r.filter,
             "Probe image lookups (footprint: bicubic or mip-mapped to the pixel's footprint)",
             projector::kLookupFilterNames);
  sub->add_option("--depth-res", o->setup.bake_res, "Resolution of depth maps baked in memory")
      ->capture_default_str()
      ->check(CLI::Range(8, 32768));
  add_choice(sub, "--depth-kind", o->setup.bake_kind, "Kind of depth maps baked in memory", projector::kDepthKindNames);
  sub->add_option("--report", o->report, "JSON report (pixels, seconds, fallbacks, legend)");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            const meshprep::Timer t0;
            if (o->at.empty() && o->probe.empty()) throw UsageError("give --at X,Y,Z or --probe NAME");
            const projector::RenderOptions& r = o->r;
            projector::RendererOptions& setup = o->setup;
            setup.exclude = split_list(o->exclude);
            const projector::Layout layout = projector::read_layout(o->layout);
            for (const auto& name : setup.exclude)
              if (layout.find(name) < 0) throw UsageError("--exclude: no probe is named '" + name + "'");
            projector::Camera cam;
            if (!o->probe.empty()) {
              const int k = layout.find(o->probe);
              if (k < 0) throw UsageError("--probe: no probe is named '" + o->probe + "'");
              cam.position = layout.probes[k].position;
            } else {
              cam.position = parse_vec3(o->at, "--at");
            }
            cam.type = o->camera == "pinhole" ? projector::Camera::Type::Pinhole : projector::Camera::Type::Equirect;
            cam.width = o->width;
            cam.height = o->height;
            cam.vfov_deg = o->fov;
            cam.yaw_deg = o->yaw;
            cam.pitch_deg = o->pitch;
            cam.ipd = o->ipd;
            if (cam.type == projector::Camera::Type::Equirect && cam.width % 2)
              throw UsageError("--width must be even for equirect");
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh);
            const projector::MultiProbeRenderer renderer(mesh, layout, setup);
            const projector::RenderResult res = renderer.render(cam, r);
            projector::write_image(o->out, res.image);
            const double total = t0.seconds();
            if (!o->report.empty()) {
              nlohmann::json legend = nlohmann::json::array();
              for (std::size_t k = 0; k < layout.probes.size(); ++k) {
                const glm::vec3 c = projector::MultiProbeRenderer::probe_color(static_cast<int>(k));
                legend.push_back(
                    {{"name", layout.probes[k].name}, {"pixels", res.probe_pixels[k]}, {"color", {c.x, c.y, c.z}}});
              }
              nlohmann::json fallbacks = nlohmann::json::object();
              std::size_t counts[6] = {0, 0, 0, 0, 0, 0};
              for (auto f : res.fallback) ++counts[static_cast<int>(f)];
              for (int f = 0; f < 6; ++f)
                fallbacks[projector::to_string(static_cast<projector::Fallback>(f))] = counts[f];
              const nlohmann::json j = {{"pixels", res.pixels},
                                        {"hit_pixels", res.hit_pixels},
                                        {"seconds_total", total},
                                        {"seconds_render", res.seconds_render},
                                        {"seconds_setup", renderer.seconds_setup()},
                                        {"fallback_fraction", res.fallback_fraction},
                                        {"mode", projector::to_string(r.mode)},
                                        {"visibility", projector::to_string(setup.visibility)},
                                        {"camera",
                                         {{"type", o->camera},
                                          {"position", {cam.position.x, cam.position.y, cam.position.z}},
                                          {"width", cam.width},
                                          {"height", cam.image_height()}}},
                                        {"probes", legend},
                                        {"fallbacks", fallbacks}};
              meshprep::write_file_atomic(o->report, j.dump(2) + "\n");
            }
            std::printf("%s: %d x %d, %.1f%% of hit pixels from a fallback, render %.2f s\n", o->out.c_str(), cam.width,
                        cam.image_height(), 100.0 * res.fallback_fraction, res.seconds_render);
            return kOk;
          }};
}

}  // namespace panoprep::cli
