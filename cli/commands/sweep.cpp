// panoprep sweep MESH --layout L.json [--dense DENSE] --param NAME=V1,V2,...
// [--param ...] --out DIR: every combination, as sweep.csv and sweep.svg.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "cli/command.h"
#include "cli/parse.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "projector/pipeline/sweep.h"
#include "projector/scene/layout.h"

namespace panoprep::cli {

Command add_sweep_command(CLI::App& app) {
  struct Opts {
    std::string mesh, layout, dense, out;
    std::vector<std::string> params;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub =
      app.add_subcommand("sweep", "Every combination of projection settings, scored: the speed / accuracy trade");
  sub->add_option("MESH", o->mesh, "The mesh to project")->required();
  sub->add_option("--layout", o->layout, "Probe layout with colour images")->required();
  sub->add_option("--dense", o->dense, "Dense mesh: also the silhouette errors against it");
  sub->add_option(
         "--param", o->params,
         "NAME=V1,V2,... (faces, cull, depth-res, depth-kind, depth-encoding, visibility, probes, spp, image-width)")
      ->required();
  sub->add_option("--out", o->out, "Folder for sweep.csv and sweep.svg")->required();
  add_verbosity_flags(sub);
  return {sub, [o]() {
            std::vector<projector::SweepParam> params;
            for (const std::string& p : o->params) {
              const std::size_t eq = p.find('=');
              if (eq == std::string::npos || eq == 0)
                throw UsageError("--param must be NAME=V1,V2,..., not '" + p + "'");
              params.push_back({p.substr(0, eq), split_list(p.substr(eq + 1))});
            }
            try {
              projector::validate_sweep(params);
            } catch (const std::invalid_argument& e) {
              throw UsageError(e.what());
            }
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh);
            meshprep::Mesh dense;
            if (!o->dense.empty()) dense = meshprep::read_mesh(o->dense);
            const std::vector<projector::SweepRow> rows =
                projector::run_sweep(mesh, o->dense.empty() ? nullptr : &dense, o->layout, layout, params);
            std::filesystem::create_directories(o->out);
            const std::filesystem::path dir(o->out);
            meshprep::write_file_atomic((dir / "sweep.csv").string(), projector::sweep_csv(params, rows));
            meshprep::write_file_atomic((dir / "sweep.svg").string(), projector::sweep_svg(rows));
            const std::vector<std::size_t> front = projector::pareto_front(rows);
            std::printf("%zu settings, %zu on the Pareto front: %s\n", rows.size(), front.size(),
                        (dir / "sweep.csv").string().c_str());
            return kOk;
          }};
}

}  // namespace panoprep::cli
