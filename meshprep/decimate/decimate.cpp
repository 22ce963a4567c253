#include "meshprep/decimate.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "meshprep/decimate/decimator.h"
#include "meshprep/decimate/spatial_order.h"
#include "meshprep/util/timer.h"

namespace meshprep {

std::ostream& operator<<(std::ostream& os, const DecimateOptions& o) {
  os << "DecimateOptions[faces ";
  if (o.target_faces > 0)
    os << "<= " << o.target_faces;
  else
    os << "(no target)";
  os << ", max error ";
  if (std::isinf(o.max_error_deg))
    os << "(no limit)";
  else
    os << o.max_error_deg << " deg";
  os << ", viewing ";
  if (o.viewing.empty())
    os << "(around the mesh)";
  else
    os << o.viewing;
  os << ", min view distance " << o.min_view_distance << " m, point viewer area ";
  if (o.point_viewer_area < 0)
    os << "(from the walk volumes)";
  else
    os << o.point_viewer_area << " m^2";
  os << ", border weight " << o.border_weight << ", contour weight " << o.contour_weight << ", contour eye spacing "
     << o.contour_eye_spacing << " m, max normal turn " << o.max_normal_turn_deg << " deg, placement regularisation "
     << o.placement_regularisation << (o.remove_pieces ? ", pieces may be removed" : ", pieces kept")
     << ", thin piece size " << o.thin_piece_size << " m, sort above spanning " << o.sort_above_spanning
     << (o.provenance ? ", provenance" : ", no provenance");
  if (!o.hidden_sources.empty()) os << ", " << o.hidden_sources.size() << " hidden faces";
  return os << "]";
}

std::ostream& operator<<(std::ostream& os, const DecimateResult& r) {
  os << "DecimateResult[" << r.input_faces << " -> " << r.output_faces << " faces, max error " << r.max_error_deg
     << " deg, " << r.collapses << " collapses in " << r.passes << " passes, " << r.pieces_removed
     << " pieces removed, " << r.vertices_split << " vertices split, " << r.thin_pieces << " thin pieces, spanning "
     << r.spanning_faces << (r.sorted_spatially ? " (sorted)" : "") << ", '" << stop_reason_text(r) << "', "
     << r.seconds << " s, ";
  if (r.sources_start.empty()) return os << "no provenance]";
  return os << "provenance of " << r.sources.size() << " faces]";
}

std::string stop_reason_text(const DecimateResult& r) {
  std::string s = to_string(r.stop);
  if (r.stop == StopReason::TargetReached && r.passed_by > 0)
    s += ", passed by " + std::to_string(r.passed_by) +
         " faces: removing a whole piece cost less than any collapse left";
  if (r.stop == StopReason::NoValidCollapse && r.last_piece_kept)
    s += ", and removing the last piece would leave nothing";
  if (r.all_hidden) s += "; no face is seen from the viewing region, so none was dropped";
  if (r.hidden_dropped > 0)
    s += ", then " + std::to_string(r.hidden_dropped) + " faces that stood for hidden faces only dropped";
  return s;
}

DecimateResult decimate(Mesh& mesh, const DecimateOptions& opt) {
  const meshprep::Timer t0;
  const double spanning = spanning_faces(mesh, decimation::kOwnBlock);
  const bool sort = spanning > opt.sort_above_spanning;
  if (sort) sort_spatially(mesh);
  decimation::Decimator d(mesh, opt);
  if (d.tracing()) std::fprintf(stderr, "setup %.1f ms\n", 1e3 * t0.seconds());
  DecimateResult r = d.run();
  r.vertices_split = d.split().vertices_split;
  r.thin_pieces = d.thin_pieces();
  r.spanning_faces = spanning;
  r.sorted_spatially = sort;
  r.seconds = t0.seconds();
  return r;
}

}  // namespace meshprep
