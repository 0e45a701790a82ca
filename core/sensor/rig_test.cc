#include "core/sensor/rig.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

using testing::TestVehicle;

TEST(RigTest, AcceptsACompleteVehicle) { EXPECT_TRUE(ValidateVehicleDescription(TestVehicle()).ok()); }

TEST(RigTest, ErrorsNameTheField) {
  auto v = TestVehicle();
  v.rig.radars[0].max_range_m = 0.1;
  Status s = ValidateVehicleDescription(v);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("vehicle.rig.radars[0].max_range_m"), std::string::npos) << s.message();

  v = TestVehicle();
  v.rig.radars[0].azimuth_fov_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ValidateVehicleDescription(v).message().find("azimuth_fov_rad"), std::string::npos);

  v = TestVehicle();
  v.rig.radars[0].model = RadarModel::kUnspecified;
  EXPECT_NE(ValidateVehicleDescription(v).message().find("model"), std::string::npos);
}

TEST(RigTest, RejectsDuplicateSensorIdsAndEmptyRigs) {
  auto v = TestVehicle();
  v.rig.radars.push_back(v.rig.radars[0]);
  EXPECT_NE(ValidateVehicleDescription(v).message().find("used twice"), std::string::npos);
  v.rig.radars.clear();
  EXPECT_NE(ValidateVehicleDescription(v).message().find("at least one"), std::string::npos);
}

TEST(RigTest, SyntheticScanOptionsAreValidatedByName) {
  auto v = TestVehicle();
  PointCloudMount lidar;
  lidar.sensor_id = "lidar";
  lidar.max_range_m = 50.0;
  lidar.synthetic_scan = SyntheticScanOptions{};
  v.rig.point_clouds.push_back(lidar);
  EXPECT_TRUE(ValidateVehicleDescription(v).ok());
  v.rig.point_clouds[0].synthetic_scan->normal_radius_m = 0.0;
  EXPECT_NE(ValidateVehicleDescription(v).message().find("vehicle.rig.point_clouds[0].synthetic_scan.normal_radius_m"),
            std::string::npos)
      << ValidateVehicleDescription(v).message();
  v.rig.point_clouds[0].synthetic_scan = SyntheticScanOptions{};
  v.rig.point_clouds[0].synthetic_scan->max_height_m = v.rig.point_clouds[0].synthetic_scan->min_height_m;
  EXPECT_NE(ValidateVehicleDescription(v).message().find("max_height_m: must be > min_height_m"), std::string::npos)
      << ValidateVehicleDescription(v).message();
  v.rig.point_clouds[0].synthetic_scan = SyntheticScanOptions{};
  v.rig.point_clouds[0].synthetic_scan->window_scans = 0;
  EXPECT_NE(ValidateVehicleDescription(v).message().find("window_scans"), std::string::npos);
}

TEST(RigTest, FindsMountsById) {
  const auto v = TestVehicle();
  ASSERT_NE(v.rig.FindRadar("front"), nullptr);
  EXPECT_EQ(v.rig.FindRadar("rear"), nullptr);
  EXPECT_TRUE(v.rig.FindRadar("front")->HasRangeRate());
}

}  // namespace
}  // namespace fleetslam
