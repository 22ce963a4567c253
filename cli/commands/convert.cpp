// panoprep convert IN OUT: reads any mesh format, writes any other.
#include <cstdio>

#include "cli/command.h"
#include "meshprep/io/mesh_io.h"

namespace panoprep::cli {

Command add_convert_command(CLI::App& app) {
  struct Opts {
    std::string in, out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("convert", "Converts a mesh between .glb .gltf .obj .ply .off .stl");
  sub->add_option("IN", o->in, "Input mesh")->required();
  sub->add_option("OUT", o->out, "Output mesh (format by extension)")->required();
  add_verbosity_flags(sub);
  return {sub, [o]() {
            meshprep::Diagnostics diag;
            const meshprep::Mesh mesh = meshprep::read_mesh(o->in, &diag);
            meshprep::write_mesh(mesh, o->out, &diag);
            print_warnings(diag.warnings);
            return kOk;
          }};
}

}  // namespace panoprep::cli
