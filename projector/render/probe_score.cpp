#include "projector/render/probe_score.h"

#include <algorithm>
#include <cmath>

#include "projector/render/fast_math.h"

namespace projector {

namespace {
// One probe against n points. Raw pointers and scalars only, so GCC 12 sees
// no aliasing and vectorises (with -fno-trapping-math for the selects).
__attribute__((target_clones("arch=x86-64-v3", "default"))) void score_loop(
    int n, float px, float py, float pz, float lw, float exact, const float* __restrict qx, const float* __restrict qy,
    const float* __restrict qz, const float* __restrict nx, const float* __restrict ny, const float* __restrict nz,
    const float* __restrict vx0, const float* __restrict vy0, const float* __restrict vz0, const float* __restrict lfp,
    float wr, float wc, float wa, float wi, float* __restrict dist_o, float* __restrict cos_o, float* __restrict cost_o,
    float* __restrict dx_o, float* __restrict dy_o, float* __restrict dz_o) {
  for (int i = 0; i < n; ++i) {
    const float vx = qx[i] - px, vy = qy[i] - py, vz = qz[i] - pz;
    const float dist = std::sqrt(vx * vx + vy * vy + vz * vz);
    const float inv = 1.0f / std::max(dist, 1e-20f);
    const float dx = vx * inv, dy = vy * inv, dz = vz * inv;
    const float ci = -(nx[i] * dx + ny[i] * dy + nz[i] * dz);
    const float angle = fast_acos(vx0[i] * dx + vy0[i] * dy + vz0[i] * dz);
    const float lr = fast_log(dist / std::max(ci, 0.05f)) - lfp[i];
    const float cost = (lr > 0 ? wr : wc) * lr + wa * angle + wi * (1.0f - ci) - lw;
    cost_o[i] = angle < exact ? -1e30f : cost;
    dist_o[i] = dist, cos_o[i] = ci, dx_o[i] = dx, dy_o[i] = dy, dz_o[i] = dz;
  }
}
}  // namespace

void score_probes(const ProbeSoA& p, const PointBatch& q, const ScoreWeights& w, const ProbeScores& out, int stride) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t o = k * std::size_t(stride);
    score_loop(q.n, p.x[k], p.y[k], p.z[k], p.log_weight[k], p.exact_angle[k], q.x, q.y, q.z, q.nx, q.ny, q.nz, q.vx,
               q.vy, q.vz, q.log_footprint, float(w.resolution), float(w.closer), float(w.angle), float(w.incidence),
               out.dist + o, out.cos_inc + o, out.cost + o, out.dx + o, out.dy + o, out.dz + o);
  }
}

}  // namespace projector
