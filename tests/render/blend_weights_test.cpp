// The blend's weights with hand answers: the unstructured-lumigraph falloff,
// a disagreeing candidate dropped where the images are smooth and kept
// (partly) where they hold detail, high dynamic range clamped.
#include "projector/render/blend_weights.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace projector;

namespace {
const BlendAgreement kOff{0.0f, 0.0f};
}

TEST(BlendWeights, WithoutAgreementTheyFallLinearlyToTheThreshold) {
  const BlendCandidate c[3] = {{0.0f, glm::vec3(0.2f)}, {0.5f, glm::vec3(0.9f)}, {1.0f, glm::vec3(0.1f)}};
  float w[3];
  blend_weights(c, 3, 2.0f, kOff, w);
  EXPECT_FLOAT_EQ(w[0], 1.001f);
  EXPECT_FLOAT_EQ(w[1], 0.75f);
  EXPECT_FLOAT_EQ(w[2], 0.5f);
  // At the threshold a weight is zero; the best keeps a weight whatever its cost.
  const BlendCandidate at[2] = {{3.0f, glm::vec3(0.5f)}, {3.5f, glm::vec3(0.5f)}};
  blend_weights(at, 2, 3.5f, kOff, w);
  EXPECT_GT(w[0], 0.0f);
  EXPECT_EQ(w[1], 0.0f);
}

TEST(BlendWeights, AgreeingColoursKeepTheLumigraphWeights) {
  const BlendCandidate c[3] = {{0.0f, glm::vec3(0.4f)}, {0.5f, glm::vec3(0.4f)}, {1.0f, glm::vec3(0.4f)}};
  float plain[3], agreeing[3];
  blend_weights(c, 3, 2.0f, kOff, plain);
  blend_weights(c, 3, 2.0f, BlendAgreement{}, agreeing);
  for (int j = 0; j < 3; ++j) EXPECT_FLOAT_EQ(agreeing[j], plain[j]);
}

TEST(BlendWeights, ADisagreeingCandidateDropsOutWhereTheImagesAreSmooth) {
  // 0.3 apart in each channel: |d|^2 = 0.27 against the default tolerance of 0.2^2.
  const BlendCandidate c[2] = {{0.0f, glm::vec3(0.5f)}, {0.5f, glm::vec3(0.2f)}};
  float w[2];
  blend_weights(c, 2, 1.0f, BlendAgreement{}, w);
  EXPECT_NEAR(w[1], 0.5f * std::exp(-0.27f / 0.04f), 1e-7f);
  blend_weights(c, 2, 1.0f, BlendAgreement{0.1f, 2.0f}, w);
  EXPECT_NEAR(w[1], 0.5f * std::exp(-27.0f), 1e-12f);
  const glm::vec3 mixed = blend_colors(c, 2, 1.0f, BlendAgreement{0.1f, 2.0f});
  EXPECT_NEAR(mixed.x, 0.5f, 1e-6f);
  // Without agreement the ghost is a third of the colour.
  EXPECT_NEAR(blend_colors(c, 2, 1.0f, kOff).x, (1.001f * 0.5f + 0.5f * 0.2f) / 1.501f, 1e-6f);
}

TEST(BlendWeights, DetailWidensTheTolerance) {
  // The same disagreement where both lookups hold detail 0.05 (|c - coarse|^2):
  // the tolerance is 0.1^2 + 2^2 (0.05 + 0.05) = 0.41.
  BlendCandidate c[2] = {{0.0f, glm::vec3(0.5f), 0.05f}, {0.5f, glm::vec3(0.2f), 0.05f}};
  float w[2];
  blend_weights(c, 2, 1.0f, BlendAgreement{0.1f, 2.0f}, w);
  EXPECT_NEAR(w[1], 0.5f * std::exp(-0.27f / 0.41f), 1e-6f);
  // A detail factor of zero ignores it.
  blend_weights(c, 2, 1.0f, BlendAgreement{0.1f, 0.0f}, w);
  EXPECT_NEAR(w[1], 0.5f * std::exp(-27.0f), 1e-12f);
}

TEST(BlendWeights, ColoursAreComparedClampedToTheDisplayRange) {
  // Two bright lookups (a sky at 5 and at 2) agree once clamped; their mean is unclamped.
  const BlendCandidate c[2] = {{0.0f, glm::vec3(5.0f)}, {0.0f, glm::vec3(2.0f)}};
  float w[2];
  blend_weights(c, 2, 1.0f, BlendAgreement{}, w);
  EXPECT_FLOAT_EQ(w[0], 1.001f);
  EXPECT_FLOAT_EQ(w[1], 1.0f);
  EXPECT_NEAR(blend_colors(c, 2, 1.0f, BlendAgreement{}).x, (1.001f * 5.0f + 2.0f) / 2.001f, 1e-5f);
}
