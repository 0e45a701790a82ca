#include "core/dataset/radarscenes_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/common/testing/shared_data.h"
#include "core/common/time.h"
#include "core/dataset/testing/drive_fixtures.h"

namespace fleetslam {
namespace {

namespace fs = std::filesystem;

class RadarScenesReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("radarscenes_" + std::to_string(::getpid()) + "/105");
    fs::remove_all(dir_.parent_path());
    testing::WriteRadarScenesSequence(dir_);
  }
  void TearDown() override { fs::remove_all(dir_.parent_path()); }
  fs::path dir_;
};

TEST_F(RadarScenesReaderTest, ReadsScansLabelsOdometryAndTheReference) {
  const auto drive = ReadRadarScenes(dir_.string());
  ASSERT_TRUE(drive.ok()) << drive.status().ToString();
  EXPECT_EQ(drive->scene, "105");
  EXPECT_EQ(drive->static_label, kRadarScenesStaticLabel);
  ASSERT_EQ(drive->rig.radars.size(), 4u);
  EXPECT_EQ(drive->rig.radars[0].sensor_id, "radar1");
  EXPECT_TRUE(drive->rig.radars[0].HasRangeRate());
  EXPECT_NEAR(drive->rig.radars[0].T_vehicle_sensor_2d().yaw_rad(), -1.48418552, 1e-9);
  EXPECT_DOUBLE_EQ(drive->rig.radars[3].T_vehicle_sensor.translation().y(), 0.873);
  size_t scans = 0, wheel = 0, imu = 0;
  for (const RecordedMessage& m : drive->messages) {
    if (const auto* s = std::get_if<RadarScan>(&m.payload)) {
      ++scans;
      ASSERT_EQ(m.detection_labels.size(), s->detections.size());
      if (s->sensor_id == "radar2" && m.stamp_ns == RelativeSecondsToStampNs(0.024)) {
        ASSERT_EQ(s->detections.size(), 2u);
        EXPECT_EQ(m.detection_labels[1], 0);
        EXPECT_DOUBLE_EQ(s->detections[1].range_m, 30.0);
        EXPECT_DOUBLE_EQ(*s->detections[1].range_rate_mps, -3.0);
        EXPECT_DOUBLE_EQ(s->detections[1].rcs_dbsm, 5.0);
      }
    } else if (const auto* w = std::get_if<WheelSpeed>(&m.payload)) {
      ++wheel;
      EXPECT_GT(w->speed_mps, 20.0);
    } else if (const auto* u = std::get_if<Imu>(&m.payload)) {
      ++imu;
      EXPECT_DOUBLE_EQ(u->angular_velocity_radps.z(), 0.01);
      EXPECT_NEAR(u->linear_acceleration_mps2.x(), 0.05 / 0.08, 1e-9);  // dv/dt over the two samples
      EXPECT_NEAR(u->linear_acceleration_mps2.y(),
                  u->angular_velocity_radps.z() * (m.stamp_ns == kRelativeDriveEpochNs ? 20.6 : 20.65), 1e-9);
    }
  }
  EXPECT_EQ(scans, 8u);
  EXPECT_EQ(wheel, 2u);  // each odometry stamp once, though every radar's index repeats it
  EXPECT_EQ(imu, 2u);
  ASSERT_EQ(drive->reference.size(), 2u);
  EXPECT_DOUBLE_EQ(drive->reference[1].T_world_vehicle.translation().x(), 1556.6);
}

TEST_F(RadarScenesReaderTest, ConflictingOdometryAndMissingScansAreErrors) {
  testing::WriteText(dir_ / "radar3" / "timestamp_and_odom.csv",
                     "timestamp_rad,timestamp_odom,x_loc,y_loc,yaw_loc,vx_ego,yaw_rate_ego\n"
                     "0.034,0.0,1555.0,540.9,-0.174,19.0,0.01\n0.109,0.08,1556.6,540.6,-0.173,20.65,0.01\n");
  auto conflict = ReadRadarScenes(dir_.string());
  ASSERT_FALSE(conflict.ok());
  EXPECT_NE(conflict.status().message().find("timestamp_odom repeats an earlier stamp"), std::string::npos)
      << conflict.status().message();
  testing::WriteRadarScenesSequence(dir_);
  fs::remove(dir_ / "radar4" / "1.csv");
  auto missing = ReadRadarScenes(dir_.string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("radar4/1.csv: missing"), std::string::npos) << missing.status().message();
}

// The real sequence: every scan, and Doppler that agrees with the car's odometry on the detections RadarScenes
// labels static, which checks the mounts, the sign of vr and the time base together.
TEST(RadarScenesSharedDataTest, Sequence105StaticDetectionsAgreeWithTheOdometry) {
  const std::string sequence = testing::SharedDataPath("radarscenes/105");
  FLEETSLAM_REQUIRE_SHARED_DATA(sequence);
  const auto drive = ReadRadarScenes(sequence);
  ASSERT_TRUE(drive.ok()) << drive.status().ToString();
  double vx_mps = 0.0, yaw_rate_radps = 0.0;
  size_t scans = 0;
  std::vector<double> residuals_mps;
  for (const RecordedMessage& m : drive->messages) {
    if (const auto* w = std::get_if<WheelSpeed>(&m.payload)) vx_mps = w->speed_mps;
    if (const auto* u = std::get_if<Imu>(&m.payload)) yaw_rate_radps = u->angular_velocity_radps.z();
    const auto* s = std::get_if<RadarScan>(&m.payload);
    if (!s) continue;
    ++scans;
    const RadarMount* mount = drive->rig.FindRadar(s->sensor_id);
    ASSERT_NE(mount, nullptr);
    const Rigid2d T = mount->T_vehicle_sensor_2d();
    // Velocity of the radar in the vehicle frame: v + w x r.
    const Eigen::Vector2d v_sensor(vx_mps - yaw_rate_radps * T.translation().y(), yaw_rate_radps * T.translation().x());
    for (size_t i = 0; i < s->detections.size(); ++i) {
      if (m.detection_labels[i] != kRadarScenesStaticLabel) continue;
      const RadarDetection& d = s->detections[i];
      const double bearing = T.yaw_rad() + d.azimuth_rad;
      const double predicted = -v_sensor.dot(Eigen::Vector2d(std::cos(bearing), std::sin(bearing)));
      residuals_mps.push_back(std::abs(*d.range_rate_mps - predicted));
    }
  }
  EXPECT_EQ(scans, 1636u + 1606u + 1618u + 1618u);
  ASSERT_GT(residuals_mps.size(), 100'000u);
  std::nth_element(residuals_mps.begin(), residuals_mps.begin() + residuals_mps.size() / 2, residuals_mps.end());
  std::printf("radarscenes 105: median |range rate - odometry prediction| on %zu static detections = %.3f m/s\n",
              residuals_mps.size(), residuals_mps[residuals_mps.size() / 2]);
  EXPECT_LT(residuals_mps[residuals_mps.size() / 2], 0.2);
}

}  // namespace
}  // namespace fleetslam
