#include "core/engine/gnss_alignment.h"

#include <gtest/gtest.h>

#include <random>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

// Odometry positions along an L-shaped drive, and the true world pose of the odometry frame.
const Rigid2d kTrueWorldOdom({120.0, -45.0}, 2.3);

Eigen::Vector2d OdomAt(double s_m) { return s_m < 60.0 ? Eigen::Vector2d(s_m, 0.0) : Eigen::Vector2d(60.0, s_m - 60.0); }

TEST(GnssAlignmentTest, WaitsForTheBaselineThenFitsTheRigidTransform) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.5);
  GnssAlignment alignment(GnssAlignmentOptions{});
  int fixes = 0;
  for (double s = 0.0; s <= 150.0; s += 10.0, ++fixes) {
    const Eigen::Vector2d odom = OdomAt(s);
    const Eigen::Vector2d world = kTrueWorldOdom * odom + Eigen::Vector2d(noise(rng), noise(rng));
    alignment.AddFix(SecondsToNanos(s / 10.0), world, 1.5, odom);
    if (s < 80.0) {
      EXPECT_EQ(alignment.state(), AlignmentState::kWaiting) << "baseline " << s << " m is too short";
    }
    if (alignment.state() == AlignmentState::kAligned) break;
  }
  ASSERT_EQ(alignment.state(), AlignmentState::kAligned);
  EXPECT_GE(alignment.fixes_used(), 5);
  // About 1.5 m / (80 m sqrt(9 / 2)) = 0.5 deg of heading error is expected; allow three sigma.
  EXPECT_NEAR(NormalizeAngle(alignment.T_world_odom().yaw_rad() - kTrueWorldOdom.yaw_rad()), 0.0, 0.03);
  EXPECT_NEAR((alignment.T_world_odom().translation() - kTrueWorldOdom.translation()).norm(), 0.0, 2.5);
  EXPECT_LT(alignment.rms_residual_m(), 3.0);
  // Frozen once aligned.
  const Rigid2d fitted = alignment.T_world_odom();
  alignment.AddFix(SecondsToNanos(20.0), Eigen::Vector2d(1e4, 1e4), 1.0, OdomAt(200.0));
  EXPECT_EQ(alignment.T_world_odom().translation(), fitted.translation());
}

TEST(GnssAlignmentTest, IgnoresFixesWorseThanTheLimitAndGivesUpAfterTheWait) {
  GnssAlignmentOptions options;
  options.max_wait_s = 30.0;
  GnssAlignment alignment(options);
  alignment.Observe(SecondsToNanos(100.0));
  for (double s = 0.0; s <= 200.0; s += 10.0) {
    alignment.AddFix(SecondsToNanos(100.0 + s / 10.0), kTrueWorldOdom * OdomAt(s), 50.0, OdomAt(s));
  }
  EXPECT_EQ(alignment.state(), AlignmentState::kWaiting);
  EXPECT_EQ(alignment.fixes_used(), 0);
  alignment.Observe(SecondsToNanos(131.0));
  EXPECT_EQ(alignment.state(), AlignmentState::kOdometry);
  EXPECT_EQ(alignment.T_world_odom().translation(), Eigen::Vector2d::Zero());
}

TEST(GnssAlignmentTest, ARigThatSendsNoFixIsInTheOdometryFrameSoon) {
  GnssAlignment alignment(GnssAlignmentOptions{});
  alignment.Observe(SecondsToNanos(1.0));
  alignment.Observe(SecondsToNanos(10.9));
  EXPECT_EQ(alignment.state(), AlignmentState::kWaiting);
  alignment.Observe(SecondsToNanos(11.1));
  EXPECT_EQ(alignment.state(), AlignmentState::kOdometry);
}

TEST(GnssAlignmentTest, InconsistentFixesAreNotAccepted) {
  GnssAlignment alignment(GnssAlignmentOptions{});
  // Fixes that jump by 100 m back and forth: no rigid transform explains them.
  for (int i = 0; i < 12; ++i) {
    const double s = 10.0 * i;
    const Eigen::Vector2d jump(i % 2 == 0 ? 0.0 : 100.0, 0.0);
    alignment.AddFix(SecondsToNanos(i), kTrueWorldOdom * OdomAt(s) + jump, 1.5, OdomAt(s));
  }
  EXPECT_EQ(alignment.state(), AlignmentState::kWaiting);
  alignment.GiveUp();
  EXPECT_EQ(alignment.state(), AlignmentState::kOdometry);
}

TEST(GnssAlignmentTest, DisabledMeansTheOdometryFrameAtOnce) {
  GnssAlignmentOptions options;
  options.enabled = false;
  GnssAlignment alignment(options);
  alignment.Observe(0);
  EXPECT_EQ(alignment.state(), AlignmentState::kOdometry);
  std::string error;
  options.min_fixes = 1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("min_fixes"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
