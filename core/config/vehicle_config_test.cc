#include "core/config/vehicle_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fleetslam {
namespace {

TEST(VehicleConfigTest, EveryShippedVehicleFileLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator("config/vehicles")) {
    const auto v = LoadVehicleYaml(entry.path().string());
    EXPECT_TRUE(v.ok()) << entry.path() << ": " << v.status().ToString();
    ++loaded;
  }
  EXPECT_GE(loaded, 1);
}

TEST(VehicleConfigTest, ParsesAMount) {
  const auto v = ParseVehicleYaml(
      "vehicle_id: t1\nradars:\n  - sensor_id: f\n    model: delphi_srr\n    T_vehicle_sensor: {x_m: 1.0, yaw_rad: 0.5}\n"
      "    azimuth_fov_rad: 2.0\n    max_range_m: 50\n    cycle_time_s: 0.05\n",
      "v.yaml");
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->map_id, "default");
  ASSERT_EQ(v->rig.radars.size(), 1u);
  EXPECT_EQ(v->rig.radars[0].model, RadarModel::kDelphiSrr);
  EXPECT_NEAR(v->rig.radars[0].T_vehicle_sensor_2d().yaw_rad(), 0.5, 1e-12);
}

TEST(VehicleConfigTest, ParsesATiltedPointCloudMountWithSyntheticScan) {
  const auto v = ParseVehicleYaml(
      "vehicle_id: t1\npoint_clouds:\n  - sensor_id: tilted\n"
      "    T_vehicle_sensor: {x_m: 3.0, z_m: 2.0, pitch_rad: 0.5}\n    max_range_m: 40\n"
      "    synthetic_scan: {window_scans: 20, insert_distance_m: 0.2, angle_bins: 360}\n"
      "  - sensor_id: plain\n    max_range_m: 40\n",
      "v.yaml");
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  ASSERT_EQ(v->rig.point_clouds.size(), 2u);
  const PointCloudMount& m = v->rig.point_clouds[0];
  ASSERT_TRUE(m.synthetic_scan.has_value());
  EXPECT_EQ(m.synthetic_scan->window_scans, 20);
  EXPECT_EQ(m.synthetic_scan->angle_bins, 360);
  EXPECT_EQ(m.synthetic_scan->normal_radius_m, SyntheticScanOptions{}.normal_radius_m);  // absent: the default
  // Pitched down: the sensor's x axis points forward and down.
  const Eigen::Vector3d x_axis = m.T_vehicle_sensor.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_axis.z(), -std::sin(0.5), 1e-12);
  EXPECT_FALSE(v->rig.point_clouds[1].synthetic_scan.has_value());

  auto bad = ParseVehicleYaml(
      "vehicle_id: t1\npoint_clouds:\n  - sensor_id: tilted\n    max_range_m: 40\n"
      "    synthetic_scan: {min_height_m: 2.0, max_height_m: 1.0}\n",
      "v.yaml");
  EXPECT_NE(bad.status().message().find("point_clouds[0].synthetic_scan.max_height_m: must be > min_height_m"),
            std::string::npos)
      << bad.status().message();
  bad = ParseVehicleYaml(
      "vehicle_id: t1\npoint_clouds:\n  - sensor_id: tilted\n    max_range_m: 40\n"
      "    synthetic_scan: {window: 20}\n",
      "v.yaml");
  EXPECT_NE(bad.status().message().find("window: unknown key"), std::string::npos) << bad.status().message();
}

TEST(VehicleConfigTest, ErrorsNameFileAndKey) {
  auto v = ParseVehicleYaml("vehicle_id: t1\ncolour: red\n", "v.yaml");
  EXPECT_NE(v.status().message().find("v.yaml:2: colour: unknown key"), std::string::npos) << v.status().message();
  v = ParseVehicleYaml("vehicle_id: t1\nradars:\n  - sensor_id: f\n    model: lidar\n", "v.yaml");
  EXPECT_NE(v.status().message().find("\"lidar\" is not one of"), std::string::npos) << v.status().message();
  v = ParseVehicleYaml("vehicle_id: t1\nradars: []\n", "v.yaml");
  EXPECT_NE(v.status().message().find("at least one"), std::string::npos) << v.status().message();
}

}  // namespace
}  // namespace fleetslam
