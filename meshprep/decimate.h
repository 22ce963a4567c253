// Silhouette-preserving decimation by edge collapse, with the error measured
// as the angle the surface moves as seen from where a viewer can be.
//
// Quadrics (Garland & Heckbert 1997) of each face's plane are weighted by
// area / D^2, D the distance from the face to the nearest viewpoint (or
// viewing volume; the region's points also add their own viewers,
// `point_viewer_area`), so that a collapse's quadric error is the
// area-weighted sum of squared tangents of the angular displacements. Its
// error in degrees is the angle whose tangent is their RMS over the area the
// collapse affects (never above 90 deg, as a piece's removal, which moves its
// faces by its radius), and collapses are ranked by the area x that angle
// (radians) squared: at small errors the quadric error itself. Open borders add
// perpendicular constraint planes (`border_weight`), so silhouettes of thin
// pieces hold; so do contour edges, with planes through the edge and each
// viewpoint it is a contour from (`contour_weight`). A collapse is refused
// when it would make the mesh non-manifold (link condition), duplicate a
// face, flip a face (its normal
// turning by more than `max_normal_turn_deg` in the collapse, or from the
// normal of the input face it descends from) or make a degenerate one.
//
// Vertices where pieces only touch (more than one fan of faces) are split
// first (meshprep/manifold.h): the link condition would refuse every
// collapse at them.
//
// Collapses are made in passes over the whole mesh (after meshoptimizer):
// each pass ranks every edge by error and takes collapses in that order, up
// to what the target needs and 1.5 x the error at which the pass would meet
// it; a survivor may collapse again in the pass, priced again, while an edge
// at a vertex it absorbed waits for the next pass. Within a pass, fixed
// blocks of vertices take their own collapses in parallel; collapses
// reaching across blocks go to a second grid of blocks, shifted by half a
// block, and those reaching across both wait for a serial walk. Results do
// not depend on the number of threads. A mesh whose order keeps near
// vertices apart is put in spatial order first. Quadrics are of positions
// about the centre of the bounds (far from the origin they keep their
// digits); positions that do not move keep their exact input values.
//
// Returns what it achieved: faces, the largest error of the collapses made
// (as seen: when some faces are hidden, over the seen faces alone), and why
// it stopped.
#pragma once

#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "meshprep/decimate/viewing_region.h"
#include "meshprep/mesh.h"
#include "meshprep/util/enum_names.h"

namespace meshprep {

/// The lengths decimation derives from the viewer's scale, as fractions of
/// the viewing region's extent (ViewingRegion::extent(); the region around
/// the mesh when none is given): a scene read in other units, with its
/// layout, decimates the same. Chosen so that the sample plaza's 42.4 m
/// gives the metres these options held as constants (1, 5, 0.6).
constexpr double kMinViewDistancePerExtent = 1.0 / 40;
constexpr double kContourEyeSpacingPerExtent = 1.0 / 8;
constexpr double kThinPieceSizePerExtent = 1.0 / 70;

struct DecimateOptions {
  std::size_t target_faces = 0;  ///< stop at or below this many faces (0: no face target)
  /// Make no collapse (or piece removal) above this error. Infinite: no
  /// error limit; 0: only what moves nothing (coplanar tessellation,
  /// collinear border vertices), a lossless reduction. With
  /// hidden_sources, a collapse's error is that of the seen faces alone
  /// (their planes' part of the quadrics), so collapses among hidden faces
  /// only are free of the limit.
  double max_error_deg = std::numeric_limits<double>::infinity();
  ViewingRegion viewing;  ///< empty: ViewingRegion::around(the mesh's bounds)
  /// Metres: D is never taken below this (an eye is not closer than that to
  /// what it looks at). Larger gives far contours more faces and near
  /// surfaces fewer. Negative (the default): kMinViewDistancePerExtent x
  /// the viewing region's extent (1.06 m for a 30 x 30 m walk volume).
  double min_view_distance = -1.0;
  /// m^2 (negative: from the walk volumes, below; 0: off). A face's planes
  /// weigh area x (1 / D^2 + this x the sum over the region's points of
  /// 1 / D_i^4): D to the nearest place, D_i to point i (both never below
  /// min_view_distance). A viewer standing at a point sees a displacement d
  /// at distance D as a relative depth error d / D over the solid angle
  /// area / D^2, which the metrics' depth test counts as area x d^2 / D^4;
  /// a walk volume's viewers, spread over its footprint A, add up to about
  /// 1 / D^2 near it, the nearest place's term. The face's area in the
  /// error's mean is weighted by the same ratio to 1 / D^2: errors stay
  /// angles from the nearest place, and the points raise their rank. From
  /// the walk volumes: A / (9 pi) (the mean footprint), which weighs a point
  /// as one of the 9 viewers a box stands for in the contour planes; no walk
  /// volume: 0, as the points are then the places themselves.
  double point_viewer_area = -1.0;
  double border_weight = 4.0;  ///< of the perpendicular planes along open borders
  /// Of the planes through contour edges and the viewpoints they are
  /// contours from (one face turned to the viewpoint, the other away;
  /// viewpoints: the points, and each box sampled on a grid, its eyes
  /// sharing the weight of 9).
  double contour_weight = 32.0;
  /// Metres between the eyes a box is sampled with for contours (a single
  /// layer across a side shorter than this): a 30 x 30 m walk volume gets
  /// 7 x 1 x 7 eyes at 5.3 m. Negative (the default):
  /// kContourEyeSpacingPerExtent x the viewing region's extent.
  double contour_eye_spacing = -1.0;
  double max_normal_turn_deg = 80.0;  ///< a face turning more than this is a flip
  /// The survivor goes to the minimiser of its quadric plus this x the
  /// quadric's mean eigenvalue x the squared distance to the edge's
  /// midpoint (when clearly better than either end): the optimum where it
  /// is well defined, the one nearest the midpoint along a tube's axis.
  double placement_regularisation = 1e-3;
  /// Whole connected pieces may vanish, at the cost of their faces moving
  /// by the piece's radius, as an angle (each face weighted as in its
  /// planes) on the scale of collapses (the note at the top of this file).
  bool remove_pieces = true;
  /// Metres (0: off). A piece thinner than this (thickness = its area /
  /// (pi x its bounds' diagonal): 2r for a tube) has its faces' planes and
  /// its removal weighted by thin_piece_size / thickness (its contour
  /// planes by the square root of that): the contour the views see per
  /// unit of area grows as 1 / thickness, and the quadric charges area:
  /// railings, balusters and cables keep their cross-sections. Negative
  /// (the default): kThinPieceSizePerExtent x the viewing region's extent
  /// (0.61 m for a 30 x 30 m walk volume).
  double thin_piece_size = -1.0;
  /// When more than this fraction of the faces spans more than one of the
  /// parallel part's blocks of consecutive vertices, the mesh is first put
  /// in spatial order (meshprep/spatial_order.h; 1: never, 0: whenever a
  /// face spans blocks). A mesh in file order usually keeps near vertices
  /// near; one that does not would have nearly every collapse wait for the
  /// serial walk.
  double sort_above_spanning = 0.1;
  /// Fill DecimateResult's provenance (off: it stays empty, and the
  /// serial walk over every input face's merges is saved).
  bool provenance = true;
  /// The face_source ids of faces no viewer sees (projector/raytrace/cull.h),
  /// sorted. They stay in the mesh while it is decimated, their planes
  /// weighted almost nothing (so that no border is cut where they were),
  /// and the output faces that stand for nothing else are dropped at the
  /// end; the target counts the others.
  std::vector<std::uint32_t> hidden_sources;
  /// Of hidden_sources, those next to seen faces (sorted; culling's ring,
  /// projector::CullOptions::ring): weighted as hidden, but an output face
  /// that stands for one of them is kept, a margin against what the
  /// sampled viewpoints miss.
  std::vector<std::uint32_t> hidden_margin;
  /// With hidden_sources: asked, once the target is met and before the
  /// faces that stand for hidden faces only are dropped, which live faces
  /// a viewer sees now (a face of hidden faces can be stretched over seen
  /// ground at no error: coplanar collapses cost nothing). It gets the live
  /// faces as a mesh and returns a flag a face (1: seen). Faces seen now
  /// count toward the target, and decimation goes on to meet it again (at
  /// most kRecheckRounds times), so the output keeps the budget and has no
  /// hole where such a face was. Empty: no recheck
  /// (projector::Preparer sets it to culling's test).
  std::function<std::vector<char>(const Mesh& live)> recheck_hidden;
};

/// Rounds of DecimateOptions::recheck_hidden at most.
constexpr int kRecheckRounds = 3;

/// `opt` with every derived length (negative) set from the viewing region
/// (opt.viewing, or the region around `bounds` when it is empty).
DecimateOptions with_derived_lengths(const DecimateOptions& opt, const Box3& bounds);

/// Why a decimation stopped.
enum class StopReason {
  TargetReached,    ///< at or below the target
  ErrorLimit,       ///< every collapse left was above max_error_deg
  NoValidCollapse,  ///< every collapse left would flip, fold or tear a face
};
inline constexpr EnumTable<StopReason, 3> kStopReasonNames{{{StopReason::TargetReached, "target faces reached"},
                                                            {StopReason::ErrorLimit, "error limit reached"},
                                                            {StopReason::NoValidCollapse, "no valid collapse left"}}};
inline const char* to_string(StopReason s) { return enum_name(kStopReasonNames, s); }

struct DecimateResult {
  std::size_t input_faces = 0, output_faces = 0;
  /// The largest error of the collapses (and piece removals) made. With
  /// hidden_sources, of the seen faces alone: the RMS angle over the seen
  /// faces a survivor stands for (0 among hidden faces only; a piece no
  /// viewer sees goes at no error).
  double max_error_deg = 0;
  std::size_t collapses = 0;
  std::size_t pieces_removed = 0;  ///< connected pieces removed whole
  std::size_t passes = 0;          ///< passes over the mesh that collapsed something
  std::size_t vertices_split = 0;  ///< non-manifold vertices split first (split_non_manifold_vertices)
  std::size_t thin_pieces = 0;     ///< pieces weighted as thin (DecimateOptions::thin_piece_size)
  std::size_t hidden_dropped = 0;  ///< output faces dropped at the end: they stood for hidden faces only
  std::size_t hidden_reseen = 0;   ///< faces of hidden faces only that recheck_hidden found seen (kept, counted)
  /// The fraction of the input's faces that spanned blocks, and whether the
  /// mesh was put in spatial order for it (DecimateOptions::sort_above_spanning).
  double spanning_faces = 0;
  bool sorted_spatially = false;
  StopReason stop = StopReason::NoValidCollapse;
  /// With TargetReached: the faces below the target, when the last step
  /// removed a whole piece that cost less than any collapse left (0: none).
  std::size_t passed_by = 0;
  /// With NoValidCollapse: only removing the last piece would have met the
  /// target (the last piece is never removed).
  bool last_piece_kept = false;
  /// Every face was hidden (hidden_sources): none was dropped.
  bool all_hidden = false;
  double seconds = 0;
  /// Provenance: output face i stands for the input faces whose face_source
  /// ids are sources[sources_start[i] .. sources_start[i + 1]) (itself
  /// included). Each input face is in exactly one list, or in none when its
  /// piece was removed. A face on a collapsed edge joins the face that takes
  /// over its area (across its other edge at the removed vertex).
  std::vector<std::uint32_t> sources_start, sources;
};

/// The stop as reports say it: to_string(stop), then ", passed by K faces:
/// removing a whole piece cost less than any collapse left", ", and removing
/// the last piece would leave nothing", "; no face is seen from the viewing
/// region, so none was dropped" and ", then N faces that stood for hidden
/// faces only dropped" where they apply.
std::string stop_reason_text(const DecimateResult& r);

/// Every option, with its units ("DecimateOptions[faces <= 2879, ...]").
std::ostream& operator<<(std::ostream& os, const DecimateOptions& o);
/// What was achieved ("DecimateResult[1439880 -> 2879 faces, max error
/// 1.51 deg, ...]"), without the provenance lists (their sizes only).
std::ostream& operator<<(std::ostream& os, const DecimateResult& r);

/// Decimates `mesh` in place (positions and faces; vertex attributes follow
/// the kept vertices, face sources and materials the kept faces).
DecimateResult decimate(Mesh& mesh, const DecimateOptions& opt);

}  // namespace meshprep
