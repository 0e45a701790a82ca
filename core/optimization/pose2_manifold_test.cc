#include "core/optimization/pose2_manifold.h"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

namespace fleetslam {
namespace {

using ceres::Vector;
using namespace ceres;  // NOLINT: the matchers of EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD live in ceres::

TEST(WrapAngleTest, WrapsToHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3.0 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), -kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(kPi / 2 + 4.0 * kPi), kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(0.3), 0.3, 1e-15);
}

TEST(Pose2ManifoldTest, InvariantsHoldAwayFromTheCut) {
  const Pose2Manifold manifold;
  Vector x(3), delta(3), y(3);
  x << 1.0, -2.0, 0.4;
  delta << 0.3, 0.1, -0.2;
  y << -0.5, 3.0, 2.9;
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
}

TEST(Pose2ManifoldTest, PlusWrapsAcrossPi) {
  const Pose2Manifold manifold;
  const double x[3] = {0.0, 0.0, kPi - 0.1};
  const double delta[3] = {1.0, 2.0, 0.3};
  double out[3];
  ASSERT_TRUE(manifold.Plus(x, delta, out));
  EXPECT_NEAR(out[0], 1.0, 1e-15);
  EXPECT_NEAR(out[1], 2.0, 1e-15);
  EXPECT_NEAR(out[2], -kPi + 0.2, 1e-12);
  double back[3];
  ASSERT_TRUE(manifold.Minus(out, x, back));
  EXPECT_NEAR(back[2], 0.3, 1e-12);  // the short way round, not -2 pi + 0.3
}

}  // namespace
}  // namespace fleetslam
