// panoprep preview MESH --layout L.json -o DIR [--dense DENSE] [--depth-res N] [--serve [PORT]]:
// the WebGL2 preview site (docs/preview.md), optionally served on loopback.
#include <cstdio>
#include <stdexcept>

#include "cli/command.h"
#include "projector/preview/preview_site.h"

namespace panoprep::cli {

Command add_preview_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, out;
    projector::PreviewOptions preview;
    int port = 8080;
    bool serve = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("preview", "Writes a walkable WebGL2 preview of the projection (a static site)");
  sub->add_option("MESH", o->mesh, "The mesh to project (usually the simplified one)")->required();
  sub->add_option("--layout", o->layout, "Probe layout with colour images")->required();
  sub->add_option("-o,--out", o->out, "Folder for the site (index.html)")->required();
  sub->add_option("--dense", o->preview.dense, "A dense mesh to toggle to");
  sub->add_option("--depth-res", o->preview.depth_res, "Width of the lat-long depth maps baked for probes without one")
      ->capture_default_str()
      ->check(CLI::Range(64, 16384));
  auto* serve = sub->add_option("--serve", o->port, "Serve the site on 127.0.0.1 at PORT (default 8080) until stopped")
                    ->expected(0, 1)
                    ->check(CLI::Range(0, 65535));
  add_verbosity_flags(sub);
  return {sub, [o, serve]() {
            const projector::PreviewSite s = projector::write_preview(o->mesh, o->layout, o->out, o->preview);
            std::printf("preview: %s (%zu probes; textures: colour %.1f MB, depth %.1f MB)\n", s.index.c_str(),
                        s.probes, s.color_bytes / 1048576.0, s.depth_bytes / 1048576.0);
            if (serve->count() > 0) {
              try {
                projector::serve_directory(o->out, o->port, [](const std::string& url) {
                  std::printf("serving: %s (Ctrl-C stops)\n", url.c_str());
                  std::fflush(stdout);
                });
              } catch (const std::runtime_error& e) {
                throw UsageError(e.what());
              }
            }
            return kOk;
          }};
}

}  // namespace panoprep::cli
