// Retopology shells: where edge collapse runs out (it never joins separate
// pieces, so a scene of thousands of pieces keeps at least a few faces
// each), clusters of pieces are replaced by one surface with the same
// outline from the viewing region, for decimation to reduce further.
//
// Two kinds, each optional:
// - Union: closed pieces (meshprep/solids.h: closed, consistently oriented,
//   normals out) whose bounds touch or overlap are replaced by their
//   Boolean union (CGAL's corefine_and_compute_union): one closed surface
//   with the faces inside gone, the outline unchanged (to rounding). A
//   piece whose union CGAL refuses (it would self-intersect or be
//   non-manifold, e.g. boxes meeting along an edge only) stays as it was.
//   Pieces are joined by shared vertices: boxes whose touching faces share
//   their corners are welded into one piece by cleaning (with one face of
//   the contact left inside), which is no solid; culling finds that face
//   hidden.
// - Wrap: pieces of any kind at most 16 alphas across whose bounds come
//   within half an alpha of each other form clusters (alpha and offset the
//   lengths that subtend the given angles from the nearest place of the
//   viewing region); a cluster of at most 64 alphas and at least
//   min_wrap_faces is replaced by CGAL's alpha wrap of it: closed,
//   2-manifold, outside the input by about the offset, when the wrap has
//   fewer faces than the cluster. The alpha's angle follows the budget:
//   with a face target B, the angle a face subtends when B faces tile the
//   view sphere (budget_angle_deg), as no finer detail survives there.
//
// Wraps are made first; unions join the closed pieces no wrap took (a
// heap's closed props go into its wrap, not into unions of their own).
//
// find_shells() makes the candidates; apply_shells() puts those chosen in
// the mesh. Which to keep is judged as seen by whoever has the views
// (projector::Preparer: the decimation with and without them, scored from
// the layout); make_shells() keeps them all.
//
// The new faces are new sources: face_source ids from first_new_source on,
// each standing for input sources (ShellResult::start and sources): every input
// face of a replaced cluster is listed once, by the new face nearest its
// centroid. compose_provenance() turns decimation's lists of the shelled
// mesh into lists of the input's sources.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "meshprep/decimate.h"
#include "meshprep/decimate/viewing_region.h"
#include "meshprep/mesh.h"
#include "meshprep/retopo/cgal_shells.h"

namespace meshprep {

/// A derived wrap offset is the wrap's angle over this (docs/decimation.md,
/// "Real art": the offsets measured).
constexpr double kWrapOffsetsPerAlpha = 10;

struct ShellOptions {
  bool unions = true;  ///< closed pieces that touch or overlap become their union
  bool wraps = false;  ///< clusters become their alpha wrap (when it has fewer faces)
  /// Degrees, from the nearest place of the viewing region: the wrap's
  /// alpha (the size of the gaps and concavities it bridges) and the gap
  /// between pieces' bounds that joins them into a cluster. Negative (the
  /// default): budget_angle_deg(the face target), at least 0.5; 0.5
  /// without a face target.
  double wrap_angle_deg = -1.0;
  /// Degrees: the wrap's offset (how far outside the input it runs; the
  /// smaller, the more faces the wrap has and the longer CGAL takes).
  /// Negative (the default): the wrap's angle / kWrapOffsetsPerAlpha, at
  /// least 0.02.
  double offset_angle_deg = -1.0;
  /// A wrap cluster needs at least this many faces (fewer: edge collapse
  /// does as well).
  std::size_t min_wrap_faces = 200;
};

struct ShellReport {
  std::size_t input_faces = 0, output_faces = 0;
  std::size_t unions = 0;             ///< union shells made
  std::size_t pieces_united = 0;      ///< closed pieces that went into them
  std::size_t union_refused = 0;      ///< pieces CGAL would not unite (left as they were)
  std::size_t wraps = 0;              ///< wrap shells made
  std::size_t pieces_wrapped = 0;     ///< pieces that went into them
  std::size_t wraps_not_smaller = 0;  ///< clusters whose wrap had no fewer faces (left as they were)
  std::size_t shells_not_better = 0;  ///< shells made but left out: judged worse as seen at the budget
  double wrap_angle_deg = 0;          ///< the alpha's angle used (ShellOptions::wrap_angle_deg, derived)
  double offset_angle_deg = 0;        ///< the offset's angle used (ShellOptions::offset_angle_deg, derived)
  std::size_t faces_replaced = 0, faces_added = 0;
  double seconds = 0;
};

struct ShellResult {
  ShellReport report;
  /// face_source ids below this are the input's; id first_new_source + k
  /// stands for the input sources sources[start[k] .. start[k + 1]) (empty
  /// when no input face was nearest it).
  std::uint32_t first_new_source = 0;
  std::vector<std::uint32_t> start{0}, sources;
  /// The replaced input faces: centroids and sources (compose_provenance's
  /// fallback).
  std::vector<glm::dvec3> replaced_centroids;
  std::vector<std::uint32_t> replaced_sources;
  std::size_t new_sources() const { return start.size() - 1; }
};

/// The options of a mode as `decimate --shells` names it: "union", "wrap"
/// or "both" (the defaults otherwise); "off": none. Throws
/// std::invalid_argument for any other name.
std::optional<ShellOptions> shell_options_for(const std::string& mode);

std::ostream& operator<<(std::ostream& os, const ShellOptions& o);
std::ostream& operator<<(std::ostream& os, const ShellReport& r);

/// Degrees: the angle one face subtends when `faces` faces tile the whole
/// view sphere (sqrt(4 pi sr / faces)): 4.5 deg for 2,000 faces.
double budget_angle_deg(std::size_t faces);

/// A shell made: the input faces it replaces (sorted) and its surface
/// (about `origin`).
struct Shell {
  std::vector<std::uint32_t> replaced;
  cgal::Soup surface;
  glm::dvec3 origin{0.0};
  bool wrap = false;
};

struct ShellCandidates {
  std::vector<Shell> shells;
  ShellReport report;  ///< what was made (unions, wraps, refusals), nothing applied yet
};

/// The shells `opt` asks for in `mesh` (welded: pieces are joined by
/// shared vertices); `viewing` (may be empty: the region around the mesh)
/// sets the wrap's lengths, `target_faces` (0: none) its angle. A piece is
/// in at most one shell. Deterministic: the same input gives the same
/// shells.
ShellCandidates find_shells(const Mesh& mesh, const ViewingRegion& viewing, const ShellOptions& opt = {},
                            std::size_t target_faces = 0);

/// Replaces the replaced faces of the shells flagged in `keep` (empty: all)
/// by their surfaces. Untouched faces keep their order and sources; the
/// shells' faces come after them, their vertices with default attributes
/// (normals from their faces when the mesh has normals). The report is the
/// candidates' with the faces counted and the shells left out
/// (shells_not_better).
ShellResult apply_shells(Mesh& mesh, const ShellCandidates& candidates, const std::vector<char>& keep = {});

/// find_shells() and apply_shells() of every shell.
ShellResult make_shells(Mesh& mesh, const ViewingRegion& viewing, const ShellOptions& opt = {},
                        std::size_t target_faces = 0);

/// Decimation's provenance of a shelled mesh (`r`, whose lists hold the
/// shelled mesh's face_source ids) in the input's sources: new ids are
/// replaced by what they stand for. An output face that then stands for
/// nothing (only new surface no input face was nearest) lists the replaced
/// input face nearest it, which is then in two lists; `output` is the
/// decimated mesh (for those).
void compose_provenance(const ShellResult& shells, const Mesh& output, DecimateResult& r);

}  // namespace meshprep
