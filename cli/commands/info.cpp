// panoprep info MESH [--json]
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "projector/report/mesh_report.h"

namespace panoprep::cli {

Command add_info_command(CLI::App& app) {
  struct Opts {
    std::string mesh;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("info", "Counts, bounds and topology of a mesh");
  sub->add_option("MESH", o->mesh, "Mesh file (.glb .gltf .obj .ply .off .stl)")->required();
  sub->add_flag("--json", o->json, "Print one JSON object");
  add_verbosity_flags(sub);
  return {sub, [o]() {
            meshprep::Diagnostics diag;
            const meshprep::Mesh mesh = meshprep::read_mesh(o->mesh, &diag);
            const meshprep::MeshStats s = meshprep::compute_stats(mesh);
            if (o->json) {
              const nlohmann::json j = projector::mesh_info_json(s, o->mesh, diag.warnings);
              std::cout << j.dump(2) << "\n";
            } else {
              print_warnings(diag.warnings);
              std::cout << o->mesh << "\n" << s;
            }
            return kOk;
          }};
}

}  // namespace panoprep::cli
