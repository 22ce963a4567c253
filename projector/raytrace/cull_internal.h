// Culling's parts (projector/raytrace/cull.h), shared by its passes: what
// every test reads, the eyes a place is tested from, and the tests of whole
// groups of faces (cull_groups.cpp). Not a public interface.
#pragma once

#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

#include "meshprep/decimate/viewing_region.h"
#include "meshprep/mesh.h"
#include "meshprep/solids.h"
#include "projector/raytrace/cull.h"
#include "projector/raytrace/ray_scene.h"

namespace projector::cull_detail {

/// A face's state as the passes decide it.
enum FaceState : char {
  kUndecided = 0,
  kSeen = 1,    ///< a ray reached it (or its group)
  kHidden = 3,  ///< its group is hidden: no face ray needed
};

/// What every test reads; built once a culling.
struct CullContext {
  CullContext(const meshprep::Mesh& mesh, const Layout& layout, const CullOptions& opt);

  const meshprep::Mesh& mesh;
  const CullOptions& opt;
  RayScene scene;
  meshprep::Solids solids;
  std::vector<glm::dvec3> viewpoints;  ///< probes, views, then the walk samples
  std::vector<Volume> region;          ///< where a viewer can be
  meshprep::ViewingRegion viewing;     ///< the same, for distances
  double extent = 0, near_spacing = 0, normal_step = 0;

  /// Appends to `eyes` the eyes a target spanning `target` is tested from:
  /// its face_test_viewpoints nearest viewpoints (by its centre) and, with
  /// near_eyes, each walk volume's places nearest it (at that height and
  /// at the volume's top, and near_spacing to either side along X and Z).
  /// `order` is scratch.
  void nearest_eyes(const meshprep::Box3& target, std::vector<std::pair<double, int>>& order,
                    std::vector<glm::dvec3>& eyes) const;
};

/// Whether a ray from one of `eyes` reaches the surface of `box` (grown by
/// a hair) unblocked, aimed at its centre, its corners or its faces'
/// centres. An eye inside reaches it.
/// `rays` counts the rays traced.
bool box_reached(const RayScene& scene, const meshprep::Box3& box, const std::vector<glm::dvec3>& eyes,
                 std::size_t& rays);

/// The group tests: sets `state` of whole pieces and cells (see
/// CullOptions::group_tests) after the images, before the face rays.
/// Adds what it did to `rep`.
void decide_groups(const CullContext& ctx, std::vector<std::atomic<char>>& state, CullReport& rep);

}  // namespace projector::cull_detail
