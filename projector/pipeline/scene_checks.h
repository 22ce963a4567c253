// The checks of an art-drop scene beyond its budgets (docs/check.md): the
// probes' colour images, where the probes stand, and the surface a viewer
// sees that no probe does. Each returns a DropCheck with a stable code, its
// value against its limit and a message saying what to do.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "meshprep/mesh.h"
#include "projector/image/image.h"
#include "projector/pipeline/verdict.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/scene/layout.h"

namespace projector {

class MultiProbeRenderer;

struct SceneCheckOptions {
  /// probe_placement: a probe nearer a surface than this fraction of the
  /// dense mesh's bounding-box diagonal fails (0.002: 10 cm in a 50 m scene).
  double min_clearance_fraction = 0.002;
  /// Rays cast from a point to tell whether it is inside a closed object.
  int inside_rays = 96;
  /// A point is inside when at least this fraction of its rays hit, and as
  /// large a fraction of those hit a surface from behind (its back face).
  double inside_fraction = 0.9;
  /// coverage: viewpoints drawn in the viewing region (plus the layout's
  /// views); those inside closed objects are skipped.
  int coverage_viewpoints = 16;
  int coverage_width = 512;  ///< equirect width of each coverage render
  std::uint64_t seed = 0x9e3779b97f4a7c15ull;
};

std::ostream& operator<<(std::ostream& os, const SceneCheckOptions& o);

/// How a point sits among the surfaces around it.
struct PointSurroundings {
  double clearance = 0;    ///< distance to the nearest surface (m); +inf for an empty mesh
  int rays = 0, hits = 0;  ///< rays cast, rays that hit
  int back_hits = 0;       ///< hits on a face seen from behind
  bool inside = false;     ///< by SceneCheckOptions::inside_fraction
};

std::ostream& operator<<(std::ostream& os, const PointSurroundings& s);

struct CoverageResult {
  DropCheck check;             ///< `coverage`: the uncovered fraction against its limit
  std::size_t viewpoints = 0;  ///< rendered (those inside closed objects skipped)
  glm::dvec3 worst{0.0};       ///< the viewpoint with the largest uncovered fraction
  double worst_fraction = 0;
  /// The 360 view from `worst`: surface in its probe's colour (probe-index
  /// view), uncovered surface red, sky black; empty when no viewpoint.
  Image picture;
};

/// Checks one scene's dense mesh and layout; the ray scene is built once.
/// `dense` and `layout` must outlive the checker.
class SceneChecker {
 public:
  SceneChecker(const meshprep::Mesh& dense, const Layout& layout, const SceneCheckOptions& opt = {});
  ~SceneChecker();

  /// `probe_image`: every probe's colour image is readable, 2:1, finite and
  /// of one size across the layout. Value: probes with a wrong image (limit
  /// 0); fail when any is wrong, warn when some or all probes name none.
  /// Unreadable files are counted and named, never thrown.
  DropCheck probe_images() const;

  /// `probe_placement`: each probe inside a walk volume (when the layout has
  /// any; warn otherwise), not inside a closed object (fail) and not nearer
  /// a surface than the clearance (fail). Value: misplaced probes (limit 0);
  /// the message names each, what is wrong and by how much.
  DropCheck probe_placement() const;

  /// `coverage`: the fraction of the surface seen from the viewing region
  /// that no probe sees (exact ray visibility): solid-angle weighted over
  /// the hit pixels of equirect renders of the dense mesh from viewpoints in
  /// the viewing region, averaged over viewpoints; fail above `limit`, warn
  /// within 10 % of it.
  CoverageResult coverage(double limit) const;

  /// The exact clearance (every face, in parallel) and the inside test.
  PointSurroundings surroundings(const glm::dvec3& p) const;

  /// The clearance a probe needs (m): the fraction of the diagonal.
  double min_clearance() const;

  /// Whether `p` is inside a closed object (the rays alone).
  bool inside(const glm::dvec3& p) const;
  /// Where coverage is judged from: the layout's views and the viewing
  /// region's samples, those inside closed objects left out.
  std::vector<glm::dvec3> viewpoints() const;
  /// The exact-visibility renderer of the dense mesh that coverage uses
  /// (every probe has a plain image: a fallback means no probe sees).
  const MultiProbeRenderer& renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace projector
