#include "projector/render/blend_weights.h"

#include <algorithm>
#include <cmath>

namespace projector {

namespace {

float clamped_distance2(const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 d = glm::clamp(a, 0.0f, 1.0f) - glm::clamp(b, 0.0f, 1.0f);
  return glm::dot(d, d);
}

}  // namespace

void blend_weights(const BlendCandidate* c, int k, float threshold, const BlendAgreement& a, float* w) {
  const float span = std::max(threshold - c[0].cost, 1e-4f);
  for (int j = 0; j < k; ++j) {
    w[j] = std::max(1.0f - (c[j].cost - c[0].cost) / span, 0.0f) + (j == 0 ? 1e-3f : 0.0f);
    if (j == 0 || a.agree <= 0 || w[j] == 0) continue;
    const float tolerance2 = a.agree * a.agree + a.detail * a.detail * (c[0].detail + c[j].detail);
    w[j] *= std::exp(-clamped_distance2(c[j].color, c[0].color) / tolerance2);
  }
}

glm::vec3 blend_colors(const BlendCandidate* c, int k, float threshold, const BlendAgreement& a) {
  constexpr int kMax = 16;
  k = std::clamp(k, 1, kMax);
  float w[kMax];
  blend_weights(c, k, threshold, a, w);
  glm::vec3 acc(0.0f);
  float sum = 0.0f;
  for (int j = 0; j < k; ++j) acc += w[j] * c[j].color, sum += w[j];
  return acc / sum;
}

}  // namespace projector
