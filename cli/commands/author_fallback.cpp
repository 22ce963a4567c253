// panoprep author-fallback SIMPLE --dense DENSE --layout L -o OUT
#include <cstdio>

#include "cli/command.h"
#include "meshprep/io/mesh_io.h"
#include "projector/pipeline/fallback_authoring.h"

namespace panoprep::cli {

Command add_author_fallback_command(CLI::App& app) {
  struct Opts {
    std::string simple, dense, layout, out;
    projector::FallbackAuthoringOptions a;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand(
      "author-fallback", "Vertex colours for a simplified mesh: flat colour from the dense mesh, best probe in alpha");
  sub->add_option("SIMPLE", o->simple, "The simplified mesh")->required();
  sub->add_option("--dense", o->dense, "The dense mesh (colours are taken from it)")->required();
  sub->add_option("--layout", o->layout, "Probe layout")->required();
  sub->add_option("-o,--output", o->out, "Mesh to write (a format with vertex colours: .glb .gltf .ply .obj .off)")
      ->required();
  sub->add_option("--samples", o->a.samples_per_face, "Samples a face")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  add_verbosity_flags(sub);
  return {sub, [o]() {
            if (meshprep::mesh_format_from_path(o->out) == meshprep::MeshFormat::Stl)
              throw UsageError("STL cannot hold vertex colours: write .glb, .gltf, .ply, .obj or .off");
            const projector::Layout layout = projector::read_layout(o->layout);
            const meshprep::Mesh simple = meshprep::read_mesh(o->simple), dense = meshprep::read_mesh(o->dense);
            const projector::FallbackAuthoringResult r = projector::author_fallbacks(simple, dense, layout, o->a);
            meshprep::write_mesh(r.mesh, o->out);
            std::printf("%s: %zu faces, %zu seen by no probe (flat colour), %zu coloured from the dense mesh\n",
                        o->out.c_str(), r.mesh.face_count(), r.unseen_faces, r.colored_from_dense);
            return kOk;
          }};
}

}  // namespace panoprep::cli
