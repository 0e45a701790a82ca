#include "tools/sim/lidar_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"

namespace fleetslam::sim {
namespace {

PointCloudMount TiltedMount(double pitch_rad) {
  PointCloudMount m;
  m.sensor_id = "tilted";
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
  m.T_vehicle_sensor.linear() = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  m.max_range_m = 40.0;
  return m;
}

TEST(LidarModelTest, TheTiltedScanLineMeetsTheGroundAheadAndWallsUpToTheirHeight) {
  LidarModel model;
  model.range_noise_m = 0.0;
  World world;
  world.walls.push_back({{-20.0, 4.0}, {20.0, 4.0}, 10.0, ObjectKind::kBuilding});  // left, 8 m high
  world.walls.push_back({{-20.0, -3.0}, {20.0, -3.0}, 0.0, ObjectKind::kCurb});     // right, 0.12 m high
  Random random(1);
  const PointCloudMount mount = TiltedMount(0.35);
  const PointCloud c = SimulateLidarSweep(mount, model, Rigid2d::Identity(), world, {}, &random);
  ASSERT_FALSE(c.points_m.empty());
  bool ground_ahead = false;
  int on_wall = 0, on_curb = 0;
  for (const Eigen::Vector3f& p_sensor : c.points_m) {
    const Eigen::Vector3d p = mount.T_vehicle_sensor * p_sensor.cast<double>();
    if (std::abs(p.y()) < 0.05 && p.x() > 0.0) {
      EXPECT_NEAR(p.z(), 0.0, 1e-6);
      EXPECT_NEAR(p.x(), 2.0 / std::tan(0.35), 1e-6);  // straight ahead: the ground 5.5 m away
      ground_ahead = true;
    }
    if (std::abs(p.y() - 4.0) < 1e-6) {
      ++on_wall;
      EXPECT_LE(p.z(), 8.0 + 1e-9);
    }
    if (std::abs(p.y() + 3.0) < 1e-6) {
      ++on_curb;
      EXPECT_LE(p.z(), 0.12 + 1e-9);
    }
  }
  EXPECT_TRUE(ground_ahead);
  EXPECT_GT(on_wall, 30);
  // The curb is met only by the beams that reach the ground right behind it.
  EXPECT_LT(on_curb, 10);
}

TEST(LidarModelTest, HeightsByKind) {
  EXPECT_GT(ObjectHeightM(ObjectKind::kBuilding).top_m, 4.0);
  EXPECT_DOUBLE_EQ(ObjectHeightM(ObjectKind::kGuardrail).bottom_m, 0.5);
  EXPECT_LT(ObjectHeightM(ObjectKind::kCurb).top_m, 0.2);
}

}  // namespace
}  // namespace fleetslam::sim
