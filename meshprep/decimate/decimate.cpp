#include "meshprep/decimate.h"

#include <algorithm>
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
  auto length = [&](double v) -> std::ostream& { return v < 0 ? os << "(derived)" : os << v << " m"; };
  os << ", min view distance ";
  length(o.min_view_distance) << ", point viewer area ";
  if (o.point_viewer_area < 0)
    os << "(from the walk volumes)";
  else
    os << o.point_viewer_area << " m^2";
  os << ", border weight " << o.border_weight << ", contour weight " << o.contour_weight << ", contour eye spacing ";
  length(o.contour_eye_spacing) << ", max normal turn " << o.max_normal_turn_deg << " deg, placement regularisation "
                                << o.placement_regularisation
                                << (o.remove_pieces ? ", pieces may be removed" : ", pieces kept")
                                << ", thin piece size ";
  length(o.thin_piece_size) << ", sort above spanning " << o.sort_above_spanning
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
  if (r.hidden_reseen > 0)
    s += "; " + std::to_string(r.hidden_reseen) + " faces of hidden faces only were seen before the drop and kept";
  if (r.hidden_dropped > 0)
    s += ", then " + std::to_string(r.hidden_dropped) + " faces that stood for hidden faces only dropped";
  return s;
}

DecimateOptions with_derived_lengths(const DecimateOptions& opt, const Box3& bounds) {
  DecimateOptions o = opt;
  const double extent = (o.viewing.empty() ? ViewingRegion::around(bounds) : o.viewing).extent();
  const double unit = extent > 0 ? extent : std::max(bounds.diagonal(), 1e-300);
  if (o.min_view_distance < 0) o.min_view_distance = kMinViewDistancePerExtent * unit;
  if (o.contour_eye_spacing < 0) o.contour_eye_spacing = kContourEyeSpacingPerExtent * unit;
  if (o.thin_piece_size < 0) o.thin_piece_size = kThinPieceSizePerExtent * unit;
  return o;
}

DecimateResult decimate(Mesh& mesh, const DecimateOptions& options) {
  const meshprep::Timer t0;
  const DecimateOptions opt = with_derived_lengths(options, mesh.bounds());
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
