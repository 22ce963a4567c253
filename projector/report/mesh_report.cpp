#include "projector/report/mesh_report.h"

namespace projector {

namespace {
nlohmann::json topology_json(const meshprep::TopologyCounts& t) {
  return {{"vertices", t.vertices},
          {"unreferenced_vertices", t.unreferenced_vertices},
          {"components", t.components},
          {"border_edges", t.border_edges},
          {"non_manifold_edges", t.non_manifold_edges}};
}
}  // namespace

nlohmann::json mesh_info_json(const meshprep::MeshStats& s, const std::string& file,
                              const std::vector<std::string>& warnings) {
  nlohmann::json welded = topology_json(s.welded);
  welded["solids"] = s.welded_solids;
  welded["faces_in_solids"] = s.welded_faces_in_solids;
  return {{"file", file},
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
          {"welded", welded},
          {"warnings", warnings}};
}

}  // namespace projector
