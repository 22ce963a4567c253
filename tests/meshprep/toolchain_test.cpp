// Guards against a compiler that folds (double)(float)x away, which the
// writers' float-exactness checks and the tests' float rounding depend on.
#include <gtest/gtest.h>

#include <vector>

#include <glm/glm.hpp>

TEST(Toolchain, DoubleToFloatRoundTripIsNotFoldedInLoops) {
  std::vector<glm::dvec3> v = {{0, 1.0 / 3.0, 0}, {0.1, 0.2, 0.3}, {1e6 + 0.123, 2, 3}};
  for (auto& p : v) p = glm::dvec3(glm::vec3(p));
  EXPECT_EQ(v[0].y, static_cast<double>(static_cast<float>(1.0 / 3.0)));
  EXPECT_NE(v[0].y, 1.0 / 3.0);
  EXPECT_EQ(v[2].x, static_cast<double>(static_cast<float>(1e6 + 0.123)));
}
