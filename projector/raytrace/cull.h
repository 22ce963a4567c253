// Culling of what no viewer can see: faces hidden from every place a
// viewer can be are removed (cull_invisible), or found for decimation to
// weigh almost nothing and drop (hidden_faces): backs of buildings,
// undersides and interiors cost nothing.
//
// Three passes: 360 ray images from the probes, the views and
// `walk_samples` seeded points of the viewing region mark the faces they
// hit; whole pieces and cells of small faces are decided by their bounds
// (CullOptions::group_tests); every face still undecided is then tested
// directly, with rays to its centroid and to
// points near its corners (small faces that image rays step over are found
// this way) from its `face_test_viewpoints` nearest viewpoints and from the
// viewing region's places nearest it and along its normal (`near_eyes`),
// except the eyes it is known hidden from without rays: a back face of a
// solid, seen from outside the solid's bounds (meshprep/solids.h). A
// face stays when any ray reaches it, or when it is within `ring` faces (by
// shared vertices) of a face that stays. Conservative where viewpoints are
// sampled: what held-out viewers see of removed faces is measured by
// bench/cull_bench.cpp (docs/decimation.md).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "meshprep/mesh.h"
#include "projector/scene/layout.h"

namespace projector {

/// Culling's lengths as fractions of the viewing region's extent: a scene
/// read in other units, with its layout, culls the same faces.
constexpr double kNearEyeSpacingPerExtent = 1.0 / 56;
constexpr double kNormalEyeStepPerExtent = 1.0 / 40;

struct CullOptions {
  /// Extra viewpoints drawn in the viewing region (seeded by `seed`).
  int walk_samples = 8;
  /// Width of the 360 ray images of the first pass (height half). They only
  /// spare face rays: every face they miss is tested directly, so the width
  /// changes the time, not which faces are found.
  int image_width = 256;
  int face_test_viewpoints = 16;  ///< the nearest viewpoints a face is tested from
  int ring = 1;                   ///< rings of faces (by shared vertices) kept around the visible ones
  /// Face rays also from each walk volume's places nearest the face (at
  /// its height and at the volume's top, and near_eye_spacing metres to
  /// either side along X and Z) and along its normal (1, 3 and 10 x
  /// normal_eye_step, either side, clamped into the volume): surfaces only
  /// a viewer close by, or one facing them, sees.
  bool near_eyes = true;
  /// Metres; negative (the default): kNearEyeSpacingPerExtent x the viewing
  /// region's extent (meshprep::ViewingRegion::extent(); 0.76 m for the
  /// sample's 30 x 30 m walk volume).
  double near_eye_spacing = -1.0;
  /// Metres; negative (the default): kNormalEyeStepPerExtent x the extent
  /// (1.06 m for the sample).
  double normal_eye_step = -1.0;
  /// A face of a solid (meshprep/solids.h: closed, consistently oriented,
  /// normals out) turned away from an eye outside the solid's bounds is
  /// hidden from it by the solid's own front: no rays from that eye.
  /// Backs and undersides of closed objects then cost no rays at all.
  bool solids_hide_their_backs = true;
  /// Groups are tested before faces, so that culling costs what is seen,
  /// not the scene's size. A connected piece (faces joined by shared
  /// vertices) that subtends less than cell_angle_deg from the nearest place
  /// of the viewing region is one cell; a larger one none of whose faces
  /// the images hit is tested by its bounds (rays from its nearest
  /// viewpoints and places to its box's centre, corners and faces' centres,
  /// stopping at the box) and goes whole when they are hidden (the
  /// furniture of a closed building). Faces of larger pieces that together
  /// subtend less than the angle share a cell too (a grid whose spacing
  /// grows with the distance). A cell is kept whole when the images hit one
  /// of its faces, else (with at least min_cell_faces, or a piece) tested by
  /// its bounds: far clutter costs a cell's rays, not a face's.
  bool group_tests = true;
  /// Degrees; the default is a pixel of a 360 image 2048 wide.
  double cell_angle_deg = 360.0 / 2048;
  int min_cell_faces = 8;
  std::uint64_t seed = 1;
};

struct CullReport {
  std::size_t input_faces = 0, removed_faces = 0, viewpoints = 0;
  std::size_t found_by_images = 0, found_by_face_rays = 0, kept_by_ring = 0;
  std::size_t face_rays = 0;         ///< rays of the second pass (to the faces the images missed)
  std::size_t spared_by_solids = 0;  ///< eyes a face's rays were spared: it is a back face of a solid from there
  /// The group tests (CullOptions::group_tests): pieces hidden by their
  /// bounds and their faces; cells, and the faces they decided seen (with
  /// a face the images hit, or their bounds reached) and hidden; their rays.
  std::size_t pieces_hidden = 0, faces_in_hidden_pieces = 0;
  std::size_t cells = 0, cell_faces_seen = 0, cell_faces_hidden = 0, group_rays = 0;
  double seconds = 0;
};

std::ostream& operator<<(std::ostream& os, const CullOptions& o);
std::ostream& operator<<(std::ostream& os, const CullReport& r);

/// Removes the faces no viewer sees from `mesh` (its vertices stay, for the
/// next clean or decimate).
CullReport cull_invisible(meshprep::Mesh& mesh, const Layout& layout, const CullOptions& opt = {});

/// The faces culling finds, left in place for decimation
/// (DecimateOptions::hidden_sources and hidden_margin): sorted face_source
/// ids.
struct HiddenFaces {
  std::vector<std::uint32_t> sources;  ///< of which no face is seen (the ring counts as hidden)
  std::vector<std::uint32_t> margin;   ///< of those, the ones with a face in the ring (CullOptions::ring)
};

/// Culling's options for decimation (`decimate --cull`, `sweep cull=on`):
/// no ring. There the hidden faces are not cut but weighted almost nothing
/// and what stands for them only is dropped; a ring's faces, kept, would
/// take output faces from what is seen.
inline CullOptions decimation_cull_options() {
  CullOptions o;
  o.ring = 0;
  return o;
}

/// The same faces as cull_invisible's, and the ring it would keep, left in
/// place. `report` (optional): what finding them did, its removed_faces
/// the faces outside the ring.
HiddenFaces hidden_faces(const meshprep::Mesh& mesh, const Layout& layout, const CullOptions& opt = {},
                         CullReport* report = nullptr);

/// Per face of `mesh`, 1 when a viewer sees it (or it is in the ring):
/// the same test, by face. Decimation's recheck of the faces that stand
/// for hidden faces only (meshprep::DecimateOptions::recheck_hidden).
std::vector<char> seen_faces(const meshprep::Mesh& mesh, const Layout& layout, const CullOptions& opt = {});

}  // namespace projector
