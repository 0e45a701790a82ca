#include "core/engine/trajectory_builder.h"

#include <gtest/gtest.h>

#include "core/common/time.h"
#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

SensorMessage At(double t_s, SensorPayload payload) {
  static uint64_t seq = 0;
  return SensorMessage{++seq, SecondsToNanos(t_s), std::move(payload)};
}

TEST(TrajectoryBuilderTest, PutsDetectionsAtTheDeadReckonedPoseThroughTheMount) {
  TrajectoryBuilder builder(testing::TestVehicle());
  builder.AddMessage(At(1.0, WheelSpeed{10.0}));
  RadarDetection d;
  d.range_m = 20.0;
  d.azimuth_rad = 0.0;
  const auto rays = builder.AddMessage(At(2.0, RadarScan{"front", {d}}));
  ASSERT_EQ(rays.size(), 1u);
  // Vehicle at x = 10 after 1 s; radar mounted 3.6 m ahead; detection 20 m further.
  EXPECT_NEAR(rays[0].origin_world_m.x(), 13.6, 1e-9);
  EXPECT_NEAR(rays[0].hit_world_m.x(), 33.6, 1e-9);
  EXPECT_NEAR(rays[0].range_sigma_m, 0.3, 1e-12);  // the mount's default
  ASSERT_EQ(builder.trajectory().size(), 1u);
  EXPECT_NEAR(builder.trajectory()[0].T_world_vehicle.x_m(), 10.0, 1e-9);
  EXPECT_EQ(builder.counters().scans, 1u);
  EXPECT_EQ(builder.counters().detections_inserted, 1u);
}

TEST(TrajectoryBuilderTest, YawRateTurnsTheVehicle) {
  TrajectoryBuilder builder(testing::TestVehicle());
  Imu imu;
  imu.angular_velocity_radps.z() = kPi / 2;  // quarter turn per second
  builder.AddMessage(At(1.0, imu));
  builder.AddMessage(At(1.0, WheelSpeed{0.0}));
  builder.AddMessage(At(2.0, GnssFix{}));
  EXPECT_NEAR(builder.CurrentPose().T_world_vehicle.yaw_rad(), kPi / 2, 1e-9);
  EXPECT_EQ(builder.counters().gnss_fixes, 1u);
}

}  // namespace
}  // namespace fleetslam
