#include "projector/probe_score.h"

#include <algorithm>
#include <cmath>

#include "projector/fast_math.h"

namespace projector {

namespace {
// Raw pointers and scalars only: GCC 12 vectorises this loop, and not the
// same loop reading through the vectors of ProbeSoA.
void score_loop(int np, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                const float* __restrict lw, const float* __restrict exact, float qx, float qy, float qz, float nx,
                float ny, float nz, float vx0, float vy0, float vz0, float log_view_footprint, float wr, float wc,
                float wa, float wi, float* __restrict dist_o, float* __restrict cos_o, float* __restrict cost_o,
                float* __restrict dx_o, float* __restrict dy_o, float* __restrict dz_o) {
  for (int k = 0; k < np; ++k) {
    const float vx = qx - px[k], vy = qy - py[k], vz = qz - pz[k];
    const float dist = std::sqrt(vx * vx + vy * vy + vz * vz);
    const float inv = 1.0f / std::max(dist, 1e-20f);
    const float dx = vx * inv, dy = vy * inv, dz = vz * inv;
    const float ci = -(nx * dx + ny * dy + nz * dz);
    const float angle = fast_acos(vx0 * dx + vy0 * dy + vz0 * dz);
    const float lr = fast_log(dist / std::max(ci, 0.05f)) - log_view_footprint;
    const float cost = (lr > 0 ? wr : wc) * lr + wa * angle + wi * (1.0f - ci) - lw[k];
    cost_o[k] = angle < exact[k] ? -1e30f : cost;
    dist_o[k] = dist, cos_o[k] = ci, dx_o[k] = dx, dy_o[k] = dy, dz_o[k] = dz;
  }
}
}  // namespace

void score_probes(const ProbeSoA& p, const glm::vec3& q, const glm::vec3& n, const glm::vec3& v,
                  float log_view_footprint, const ScoreWeights& w, const ProbeScores& out) {
  score_loop(static_cast<int>(p.size()), p.x.data(), p.y.data(), p.z.data(), p.log_weight.data(), p.exact_angle.data(),
             q.x, q.y, q.z, n.x, n.y, n.z, v.x, v.y, v.z, log_view_footprint, float(w.resolution), float(w.closer),
             float(w.angle), float(w.incidence), out.dist, out.cos_inc, out.cost, out.dx, out.dy, out.dz);
}

}  // namespace projector
