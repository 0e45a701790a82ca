#include "core/config/vehicle_config.h"

#include <gtest/gtest.h>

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
