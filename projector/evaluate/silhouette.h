// Silhouette error of a simplified mesh against the dense one, from
// viewpoints (CONTRACT.md `silhouette`), with solid-angle weights:
//   coverage_error      area where exactly one mesh is hit / area where either is
//   wrong_surface       area where both are hit but the distances differ by more
//                       than `depth_tolerance` (2 %) of the dense distance / the same union
//   contour_chamfer_deg mean symmetric angular distance between the two meshes'
//                       depth-discontinuity contours, in degrees
// Contour rule: a hit pixel is on the contour when a 4-neighbour (wrapping in
// longitude, clamped in latitude) is a miss, or when the neighbour's hit is
// farther by more than `contour_threshold` x the pixel's distance AND lies
// off the pixel's tangent plane by more than that much (so grazing planes
// and concave corners are not contours; occluding edges are, on their near
// side). When one mesh has contours and the other none, the chamfer is 180.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "meshprep/mesh.h"
#include "projector/image/image.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/scene/layout.h"

namespace projector {

/// Distance, unit normal and face per pixel of a 360 view (+inf and no face
/// where nothing is hit).
struct DepthView {
  int width = 0, height = 0;
  std::vector<float> dist;
  std::vector<glm::vec3> normal;
  std::vector<std::uint32_t> face;  ///< the mesh's face index; 0xffffffff: none
  bool hit(std::size_t i) const { return std::isfinite(dist[i]); }
};

DepthView render_depth_view(const RayScene& scene, const glm::dvec3& at, int width);

/// Contour mask by the rule above.
std::vector<char> contour_pixels(const DepthView& v, double threshold = 0.05);

/// Mean symmetric angular distance, degrees, between two contour masks of
/// the same lat-long size (exact angles between pixel centres).
double contour_chamfer_deg(const std::vector<char>& a, const std::vector<char>& b, int width, int height);

/// The contour measures between the dense mesh's contour pixels `dense`
/// and the simplified one's `simple` (docs/metrics.md). Distances are
/// great-circle angles between pixel centres, each pixel's to the nearest
/// pixel of the other set.
///   recall    = the share of dense pixels with a simple pixel within tau,
///   precision = the share of simple pixels with a dense pixel within tau,
///   f         = 2 P R / (P + R) (0 when both are 0),
///   chamfer_trunc_deg = the mean of the two directions' means of each
///               distance capped at `cap_deg`.
/// No contour on either side: all 1 and 0 degrees; on one side only: the
/// empty side's measure 1, the other's 0, f 0, and the truncated chamfer cap_deg.
struct ContourScores {
  double precision = 1, recall = 1, f = 1;
  double chamfer_trunc_deg = 0;
};
ContourScores contour_scores(const std::vector<char>& dense, const std::vector<char>& simple, int width, int height,
                             double tau_deg = 0.5, double cap_deg = 2.0);

struct SilhouetteOptions {
  int width = 1024;               ///< lat-long width of the depth renders
  double depth_tolerance = 0.02;  ///< wrong surface beyond this fraction of the dense distance
  double contour_threshold = 0.05;
  double contour_tolerance_deg = 0.5;  ///< tau of the boundary F-score, degrees
  double chamfer_cap_deg = 2.0;        ///< each distance's cap in the truncated chamfer, degrees
  int walk_samples = 0;                ///< extra viewpoints sampled in the walk volumes
  std::uint64_t seed = 1;
  std::string images_dir;  ///< when set: <name>_diff.png and <name>_contours.png
  /// Also charge every erring pixel to the dense mesh's connected piece that
  /// made it (SilhouetteReport::pieces).
  bool by_piece = false;
};

struct ViewpointSilhouette {
  std::string name;
  glm::dvec3 position{0.0};
  double coverage_error = 0, wrong_surface = 0, contour_chamfer_deg = 0;
  /// The boundary F-score at contour_tolerance_deg and its parts, and the
  /// truncated chamfer (ContourScores; the mean's are the viewpoints' means;
  /// not charged to pieces).
  double contour_f = 0, contour_precision = 0, contour_recall = 0, contour_chamfer_trunc_deg = 0;
};

/// The share of the mean metrics that one connected piece of the dense mesh
/// carries: each erring pixel (uncovered, wrong, or a contour pixel at some
/// distance from the other mesh's contours) is charged to the piece that
/// made it. Where the simplified mesh stands nearer, that is the dense piece
/// nearby at the simplified mesh's depth (not the one revealed behind it);
/// elsewhere the piece the dense mesh shows there, or at a neighbouring
/// pixel. The pieces' shares and the unattributed one add up to the mean.
struct PieceSilhouette {
  std::uint32_t piece = 0;  ///< pieces are numbered by their first face in the dense mesh
  std::size_t faces = 0;    ///< dense faces in the piece
  meshprep::Box3 bounds;
  double coverage_error = 0, wrong_surface = 0, contour_chamfer_deg = 0;
};

struct SilhouetteReport {
  std::vector<ViewpointSilhouette> viewpoints;
  ViewpointSilhouette mean;  ///< name "mean"
  /// With SilhouetteOptions::by_piece: every piece with a share, largest
  /// chamfer share first (then coverage, wrong surface, piece number).
  std::vector<PieceSilhouette> pieces;
  ViewpointSilhouette unattributed;  ///< the share charged to no piece; name "unattributed"
  double seconds = 0;
};

/// "name (x, y, z): coverage ..., wrong surface ..., chamfer ... deg".
std::ostream& operator<<(std::ostream& os, const ViewpointSilhouette& v);
std::ostream& operator<<(std::ostream& os, const SilhouetteOptions& o);
/// "piece 14 (15232 faces, Box3[...]): coverage ..., wrong surface ..., chamfer ... deg".
std::ostream& operator<<(std::ostream& os, const PieceSilhouette& p);
/// The mean, the number of viewpoints and pieces, and the time.
std::ostream& operator<<(std::ostream& os, const SilhouetteReport& r);

/// Per pixel, what it adds to each metric of its viewpoint (x coverage, y
/// wrong surface, z chamfer): the viewpoint's metrics are their sums.
using PixelShares = std::vector<glm::dvec3>;

/// The metrics between two depth views of the same viewpoint; with `diff`
/// and `contours` set, also the images (only dense: red, only simple: blue,
/// wrong surface: yellow, agreeing: grey; contours: dense green, simple
/// magenta, both white).
/// With `shares` set, also each pixel's share of them.
ViewpointSilhouette compare_depth_views(const DepthView& dense, const DepthView& simple, const SilhouetteOptions& opt,
                                        Image* diff = nullptr, Image* contours = nullptr,
                                        PixelShares* shares = nullptr);

/// From every probe and view of `layout` (and `walk_samples` random points
/// of its viewing region).
SilhouetteReport silhouette(const meshprep::Mesh& dense, const meshprep::Mesh& simple, const Layout& layout,
                            const SilhouetteOptions& opt);
/// silhouette() of each of `simple` against `dense`, the dense mesh's views
/// rendered once (each report's seconds: the whole call's). Images
/// (opt.images_dir) only for one simplified mesh: std::invalid_argument
/// otherwise.
std::vector<SilhouetteReport> silhouettes(const meshprep::Mesh& dense, const std::vector<const meshprep::Mesh*>& simple,
                                          const Layout& layout, const SilhouetteOptions& opt);

}  // namespace projector
