#include "core/dataset/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

// Poses of a vehicle on a circle of radius 20 m at 10 m/s (yaw rate 0.5 rad/s), every 10 ms.
std::vector<NuScenesEgoPose> Circle() {
  std::vector<NuScenesEgoPose> poses;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.01 * k, yaw = 0.5 * t;
    NuScenesEgoPose p;
    p.stamp_ns = SecondsToNanos(t);
    p.T_global_vehicle = Eigen::Translation3d(20.0 * std::sin(yaw), 20.0 * (1.0 - std::cos(yaw)), 0.0) *
                         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    poses.push_back(p);
  }
  return poses;
}

TEST(GroundTruthTest, InterpolatesAndDifferentiatesPoses) {
  const auto poses = Circle();
  const StatusOr<Rigid2d> mid = InterpolatePose2d(poses, SecondsToNanos(1.005));
  ASSERT_TRUE(mid.ok());
  EXPECT_NEAR(mid->yaw_rad(), 0.5025, 1e-9);
  EXPECT_EQ(InterpolatePose2d(poses, SecondsToNanos(5.0)).status().code(), StatusCode::kOutOfRange);
  const StatusOr<EgoVelocity> v = FiniteDifferenceEgoVelocity(poses, SecondsToNanos(2.0), 0.1);
  ASSERT_TRUE(v.ok());
  // Central difference of a circle: chord speed 10 * sin(0.05) / 0.05 along the heading.
  EXPECT_NEAR(v->velocity_vehicle_mps.x(), 10.0 * std::sin(0.05) / 0.05, 1e-3);
  EXPECT_NEAR(v->velocity_vehicle_mps.y(), 0.0, 1e-3);
  EXPECT_NEAR(v->yaw_rate_radps, 0.5, 1e-6);
  EXPECT_FALSE(FiniteDifferenceEgoVelocity(poses, SecondsToNanos(0.05), 0.1).ok());
}

TEST(GroundTruthTest, BoxFootprintIsOrientedGrownAndMoved) {
  NuScenesBox box;
  box.center_global_m = Eigen::Vector3d(10.0, 5.0, 1.0);
  box.size_m = Eigen::Vector3d(2.0, 4.0, 1.5);  // width 2, length 4
  box.yaw_global_rad = kPi / 2;                 // length along global y
  box.stamp_ns = 0;
  EXPECT_TRUE(BoxFootprintContains(box, {10.0, 6.9}, 0, 0.0));
  EXPECT_FALSE(BoxFootprintContains(box, {11.5, 5.0}, 0, 0.0));
  EXPECT_TRUE(BoxFootprintContains(box, {11.5, 5.0}, 0, 0.6));
  box.velocity_global_mps = Eigen::Vector2d(10.0, 0.0);
  EXPECT_TRUE(BoxFootprintContains(box, {11.0, 5.0}, SecondsToNanos(0.1), 0.0));
  EXPECT_FALSE(BoxFootprintContains(box, {9.5, 5.0}, SecondsToNanos(0.1), 0.0));
}

}  // namespace
}  // namespace fleetslam
