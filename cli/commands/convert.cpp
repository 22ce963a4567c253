// panoprep convert IN OUT [--scale S] [--translate X,Y,Z] [--layout L --layout-out L2]:
// reads any mesh format, writes any other, optionally in other units or
// elsewhere, its layout moved with it.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cli/command.h"
#include "cli/parse.h"
#include "meshprep/io/mesh_io.h"
#include "projector/scene/layout.h"

namespace panoprep::cli {

Command add_convert_command(CLI::App& app) {
  struct Opts {
    std::string in, out, translate, layout, layout_out;
    double scale = 1.0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("convert", "Converts a mesh between .glb .gltf .obj .ply .off .stl");
  sub->add_option("IN", o->in, "Input mesh")->required();
  sub->add_option("OUT", o->out, "Output mesh (format by extension)")->required();
  sub->add_option("--scale", o->scale, "Multiplies every position (0.01: centimetres to metres)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            const double s = std::strtod(v.c_str(), nullptr);
            return s > 0 && std::isfinite(s) ? std::string() : "--scale must be a positive number, got " + v;
          },
          "POSITIVE"));
  sub->add_option("--translate", o->translate, "X,Y,Z added after scaling (metres)");
  auto* layout = sub->add_option("--layout", o->layout, "A layout to move with the mesh");
  sub->add_option("--layout-out", o->layout_out, "Where the moved layout goes (its depth maps dropped: bake again)")
      ->needs(layout);
  layout->needs(sub->get_option("--layout-out"));
  add_verbosity_flags(sub);
  return {sub, [o]() {
            const glm::dvec3 offset = o->translate.empty() ? glm::dvec3(0.0) : parse_vec3(o->translate, "--translate");
            projector::Layout moved;
            if (!o->layout.empty())
              moved = projector::scaled_and_moved(projector::read_layout(o->layout), o->scale, offset);
            meshprep::Diagnostics diag;
            meshprep::Mesh mesh = meshprep::read_mesh(o->in, &diag);
            meshprep::scale_and_move(mesh, o->scale, offset);
            const std::string problem = meshprep::position_range_problem(mesh);
            if (!problem.empty()) throw UsageError("--scale / --translate: once moved, " + problem);
            meshprep::write_mesh(mesh, o->out, &diag);
            if (!o->layout_out.empty()) projector::write_layout(o->layout_out, moved);
            print_warnings(diag.warnings);
            return kOk;
          }};
}

}  // namespace panoprep::cli
