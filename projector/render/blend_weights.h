// The soft blend of the best k visible probes for one surface point.
//
// Weights: the unstructured-lumigraph ones, w_j = max(1 - (cost_j - cost_0)
// / (threshold - cost_0), 0) (+ 1e-3 for the best), falling with the
// log-cost above the best and reaching zero at `threshold`, the next-best
// candidate's cost. With agreement on (agree > 0), each other candidate's
// weight is scaled by
//     exp(-|c_j - c_0|^2 / (agree^2 + detail^2 (d_0 + d_j))),
// c: the candidates' colours clamped to [0, 1] (linear RGB); d: each
// candidate's local detail, |c - coarse|^2 with `coarse` the same lookup two
// pyramid levels coarser. Where the images are smooth, a candidate that
// disagrees with the best shows another surface there (the ghost of a thing
// the mesh lacks, a parallax error) and drops out; where they hold fine
// detail, candidates differ by how each resampled it, and averaging them
// lowers that noise. Along the edge of a ghost its own lookups hold detail
// too, so there it is dropped only in part. docs/benchmarks.md ("Between
// the probes") has what each term gained and the defaults' sweep.
#pragma once

#include <glm/glm.hpp>

namespace projector {

struct BlendCandidate {
  float cost = 0;         ///< the probe's log-cost (probe_score.h), candidates ordered best first
  glm::vec3 color{0.0f};  ///< its lookup, linear RGB
  float detail = 0;       ///< |color - coarse|^2, clamped colours (0: none measured)
};

/// The ranges the programs accept for BlendAgreement's fields (from 0).
inline constexpr float kMaxBlendAgree = 10.0f, kMaxBlendDetail = 100.0f;

struct BlendAgreement {
  float agree = 0.2f;   ///< colour distance (linear RGB in [0, 1]) at which a weight falls by e; 0: off
  float detail = 2.0f;  ///< the tolerance grows by this x the two candidates' local detail
};

/// The weights of `k` >= 1 candidates (best first) into `w` (not normalised;
/// the best's is > 0). `threshold`: the cost at which a weight reaches zero.
void blend_weights(const BlendCandidate* c, int k, float threshold, const BlendAgreement& a, float* w);

/// The weighted mean of the candidates' colours by blend_weights().
glm::vec3 blend_colors(const BlendCandidate* c, int k, float threshold, const BlendAgreement& a);

}  // namespace projector
