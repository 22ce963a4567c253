// The score of every probe for one surface point: a log-cost, lowest wins.
//   cost = resolution x ln(r) if r > 1, closer x ln(r) if r <= 1
//        + angle x (angle between the viewer's ray and the probe's, radians)
//        + incidence x (1 - cos incidence at the probe)
//        - ln(weight),
//   r = probe footprint / viewer footprint, footprint = distance / max(cos
//   incidence, 0.05). A probe whose ray is within half a texel of the
//   viewer's gets -1e30 (it sees what the viewer sees, so a render at a probe
//   gives its image back). Influence volumes and visibility are the caller's.
//
// The loop over probes is branch-free and vectorises (probe_score.cpp is
// compiled with -fno-trapping-math so that GCC if-converts the selects).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace projector {

struct ScoreWeights {
  // Defaults: the best of bench/render_bench's PANOPREP_SWEEP_WEIGHTS=1 sweep (docs/projector.md).
  double angle = 0.1;       ///< per radian between the viewer's and the probe's ray
  double resolution = 1.0;  ///< per e-fold of footprint ratio, for a coarser probe than the viewer
  double closer = 0.25;     ///< per e-fold of footprint ratio, for a sharper one (a gain)
  double incidence = 0.0;   ///< for a grazing probe (cos = 0); the footprint already counts incidence
  double outside_volume = 0.25;
  /// For a probe whose image shows another surface at the point: its scene
  /// depth (Probe::scene_depth) differs from the point's distance by more
  /// than `other_surface_tolerance` of it (a thing the mesh lacks stands in
  /// front, or the mesh stands in front of the surface). Only where a probe
  /// has a scene depth map.
  double other_surface = 1.0;
  double other_surface_tolerance = 0.1;
};

/// Probe positions (relative to the scene's origin, in float) and constants,
/// as a structure of arrays.
struct ProbeSoA {
  std::vector<float> x, y, z;
  std::vector<float> log_weight;   ///< ln(probe weight)
  std::vector<float> exact_angle;  ///< half a texel of the probe's image, radians
  std::size_t size() const { return x.size(); }
};

/// A batch of surface points (scene-relative), each with its unit normal
/// facing the viewer, the viewer's unit ray direction and ln of the viewer's
/// footprint (distance / max(cos view, 0.05)); arrays of n floats.
struct PointBatch {
  int n;
  const float *x, *y, *z, *nx, *ny, *nz, *vx, *vy, *vz, *log_footprint;
};

/// Outputs, probe-major: probe k, point i at [k * stride + i].
struct ProbeScores {
  float *dist, *cos_inc, *cost, *dx, *dy, *dz;  ///< distance, cos incidence (<= 0: back side), cost, unit dir
};

/// Scores every probe for every point of the batch. The loop runs over the
/// points for one probe at a time, so all vector lanes are busy whatever the
/// number of probes.
void score_probes(const ProbeSoA& probes, const PointBatch& points, const ScoreWeights& w, const ProbeScores& out,
                  int stride);

}  // namespace projector
