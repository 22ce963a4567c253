// panoprep info MESH [--json]
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"

namespace panoprep::cli {

namespace {
nlohmann::json topology_json(const meshprep::TopologyCounts& t) {
  return {{"vertices", t.vertices},
          {"unreferenced_vertices", t.unreferenced_vertices},
          {"components", t.components},
          {"border_edges", t.border_edges},
          {"non_manifold_edges", t.non_manifold_edges}};
}
nlohmann::json welded_json(const meshprep::MeshStats& s) {
  nlohmann::json j = topology_json(s.welded);
  j["solids"] = s.welded_solids;
  j["faces_in_solids"] = s.welded_faces_in_solids;
  return j;
}
}  // namespace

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
              nlohmann::json j = {
                  {"file", o->mesh},
                  {"vertices", s.vertices},
                  {"faces", s.faces},
                  {"bounds",
                   {{"min", {s.bounds.min.x, s.bounds.min.y, s.bounds.min.z}},
                    {"max", {s.bounds.max.x, s.bounds.max.y, s.bounds.max.z}}}},
                  {"materials", s.materials},
                  {"textured_materials", s.textured_materials},
                  {"attributes", {{"normals", s.has_normals}, {"uv0", s.has_uv0}, {"colors", s.has_colors}}},
                  {"degenerate_faces", s.degenerate_faces},
                  {"components", s.as_indexed.components},
                  {"border_edges", s.as_indexed.border_edges},
                  {"non_manifold_edges", s.as_indexed.non_manifold_edges},
                  {"unreferenced_vertices", s.as_indexed.unreferenced_vertices},
                  {"welded", welded_json(s)},
                  {"warnings", diag.warnings}};
              std::cout << j.dump(2) << "\n";
            } else {
              print_warnings(diag.warnings);
              std::cout << o->mesh << "\n" << s;
            }
            return kOk;
          }};
}

}  // namespace panoprep::cli
