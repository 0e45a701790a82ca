#include "core/dataset/recorded_drive.h"

#include <gtest/gtest.h>

#include "core/common/math.h"

namespace fleetslam {
namespace {

ReferencePose Pose(int64_t stamp_ns, double x_m, double yaw_rad) {
  ReferencePose p;
  p.stamp_ns = stamp_ns;
  p.T_world_vehicle.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.T_world_vehicle.translation() = Eigen::Vector3d(x_m, 0.0, 0.0);
  return p;
}

TEST(RecordedDriveTest, RelativeSecondsStartAfterTheEpoch) {
  EXPECT_EQ(RelativeSecondsToStampNs(0.0), kRelativeDriveEpochNs);
  EXPECT_EQ(RelativeSecondsToStampNs(0.004323), kRelativeDriveEpochNs + 4'323'000);
}

TEST(RecordedDriveTest, InterpolatesPositionAndRotationBetweenNeighbours) {
  const std::vector<ReferencePose> reference = {Pose(100, 0.0, 0.0), Pose(200, 2.0, kPi / 2),
                                                Pose(1'000'000'000, 3.0, 0)};
  const auto T = InterpolateReference(reference, 150, 0.5);
  ASSERT_TRUE(T.has_value());
  EXPECT_NEAR(T->translation().x(), 1.0, 1e-12);
  const Eigen::Vector3d x_axis = T->rotation().col(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), kPi / 4, 1e-9);
  ASSERT_TRUE(InterpolateReference(reference, 200, 0.5).has_value());
  EXPECT_NEAR(InterpolateReference(reference, 200, 0.5)->translation().x(), 2.0, 1e-12);
  EXPECT_FALSE(InterpolateReference(reference, 99, 0.5).has_value());           // before the span
  EXPECT_FALSE(InterpolateReference(reference, 500'000'000, 0.5).has_value());  // across a 1 s gap
  EXPECT_FALSE(InterpolateReference({}, 150, 0.5).has_value());
}

TEST(RecordedDriveTest, SortKeepsTheReadersOrderWithinAStamp) {
  std::vector<RecordedMessage> m = {{20, WheelSpeed{1.0}, {}}, {10, WheelSpeed{2.0}, {}}, {20, Imu{}, {}}};
  SortByStamp(&m);
  EXPECT_EQ(m[0].stamp_ns, 10);
  EXPECT_TRUE(std::holds_alternative<WheelSpeed>(m[1].payload));
  EXPECT_TRUE(std::holds_alternative<Imu>(m[2].payload));
}

}  // namespace
}  // namespace fleetslam
