#include "core/dataset/nuscenes_sweeps_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/common/math.h"
#include "core/common/testing/shared_data.h"
#include "core/common/time.h"
#include "core/dataset/testing/drive_fixtures.h"

namespace fleetslam {
namespace {

namespace fs = std::filesystem;

class NuScenesSweepsReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nuscenes_sweeps_" + std::to_string(::getpid()) + "/scene-0001");
    fs::remove_all(dir_.parent_path());
    testing::WriteNuScenesSweepsScene(dir_);
  }
  void TearDown() override { fs::remove_all(dir_.parent_path()); }
  fs::path dir_;
};

TEST_F(NuScenesSweepsReaderTest, ReadsEverySweepWithItsStampMountAndTheOdometryInputs) {
  const auto drive = ReadNuScenesSweeps(dir_.string());
  ASSERT_TRUE(drive.ok()) << drive.status().ToString();
  EXPECT_EQ(drive->dataset, "nuscenes-sweeps");
  EXPECT_EQ(drive->scene, "scene-0001");
  ASSERT_EQ(drive->rig.radars.size(), 5u);
  EXPECT_EQ(drive->rig.radars[1].sensor_id, "RADAR_FRONT_LEFT");
  EXPECT_EQ(drive->rig.radars[3].sensor_id, "RADAR_BACK_LEFT");
  EXPECT_DOUBLE_EQ(drive->rig.radars[2].T_vehicle_sensor.translation().x(), 2.0);
  EXPECT_EQ(drive->rig.radars[0].model, RadarModel::kContinentalArs408);
  size_t scans = 0, wheel = 0, imu = 0;
  for (size_t i = 0; i < drive->messages.size(); ++i) {
    const RecordedMessage& m = drive->messages[i];
    if (i > 0) {
      EXPECT_GE(m.stamp_ns, drive->messages[i - 1].stamp_ns);
    }
    if (const auto* s = std::get_if<RadarScan>(&m.payload)) {
      ++scans;
      if (s->sensor_id == "RADAR_FRONT" && m.stamp_ns == RelativeSecondsToStampNs(0.02)) {
        ASSERT_EQ(s->detections.size(), 2u);
        const RadarDetection& d = s->detections[1];  // (0, 20) moving at (0, -2): range rate -2
        EXPECT_NEAR(d.range_m, 20.0, 1e-9);
        EXPECT_NEAR(d.azimuth_rad, kPi / 2, 1e-9);
        ASSERT_TRUE(d.range_rate_mps.has_value());
        EXPECT_NEAR(*d.range_rate_mps, -2.0, 1e-9);
        EXPECT_DOUBLE_EQ(d.rcs_dbsm, -3.5);
        ASSERT_TRUE(d.ars408.has_value());
        EXPECT_EQ(d.ars408->invalid_state, 9u);
        EXPECT_EQ(d.ars408->dyn_prop, 0u);
        EXPECT_EQ(d.ars408->cluster_id, 1u);
        EXPECT_DOUBLE_EQ(d.ars408->x_rms_m, 0.616);
      }
    } else if (const auto* w = std::get_if<WheelSpeed>(&m.payload)) {
      ++wheel;
      EXPECT_NEAR(w->speed_mps, 300.0 * 2.0 * kPi * kNuScenesWheelRadiusM / 60.0, 1e-9);
    } else if (const auto* u = std::get_if<Imu>(&m.payload)) {
      ++imu;
      EXPECT_DOUBLE_EQ(u->angular_velocity_radps.z(), 0.1);
      EXPECT_DOUBLE_EQ(u->linear_acceleration_mps2.x(), 0.5);
    }
  }
  EXPECT_EQ(scans, 10u);
  EXPECT_EQ(wheel, 2u);
  EXPECT_EQ(imu, 1u);
  ASSERT_EQ(drive->reference.size(), 3u);
  EXPECT_EQ(drive->reference[0].stamp_ns, kRelativeDriveEpochNs);
  EXPECT_DOUBLE_EQ(drive->reference[2].T_world_vehicle.translation().x(), 102.0);
}

TEST_F(NuScenesSweepsReaderTest, ErrorsNameTheFileThatDoesNotFit) {
  fs::remove(dir_ / "radar" / "left" / "2.csv");
  auto missing = ReadNuScenesSweeps(dir_.string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("left/2.csv: missing"), std::string::npos) << missing.status().message();

  testing::WriteText(dir_ / "radar" / "left" / "2.csv", "x,y\n1,2\n");
  auto columns = ReadNuScenesSweeps(dir_.string());
  ASSERT_FALSE(columns.ok());
  EXPECT_NE(columns.status().message().find("left/2.csv: no column 'vx'"), std::string::npos)
      << columns.status().message();

  testing::WriteNuScenesSweepsScene(dir_);
  testing::WriteText(dir_ / "radar" / "left" / "3.csv", "x,y\n");
  auto extra = ReadNuScenesSweeps(dir_.string());
  ASSERT_FALSE(extra.ok());
  EXPECT_NE(extra.status().message().find("more sweep files than the 2 stamps"), std::string::npos);

  EXPECT_EQ(ReadNuScenesSweeps((dir_ / "radar").string()).status().code(), StatusCode::kNotFound);
}

// The real extract: every sweep of every radar, and wheel speeds that agree with the reference's speed.
TEST(NuScenesSweepsSharedDataTest, Scene0061WheelSpeedsAgreeWithTheReference) {
  const std::string scene = testing::SharedDataPath("nuscenes-radar-sweeps/scene-0061");
  FLEETSLAM_REQUIRE_SHARED_DATA(scene);
  const auto drive = ReadNuScenesSweeps(scene);
  ASSERT_TRUE(drive.ok()) << drive.status().ToString();
  size_t scans = 0;
  std::vector<double> relative_errors;
  for (const RecordedMessage& m : drive->messages) {
    if (std::holds_alternative<RadarScan>(m.payload)) ++scans;
    const auto* w = std::get_if<WheelSpeed>(&m.payload);
    if (!w) continue;
    const auto a = InterpolateReference(drive->reference, m.stamp_ns - 50'000'000, 0.5);
    const auto b = InterpolateReference(drive->reference, m.stamp_ns + 50'000'000, 0.5);
    if (!a || !b) continue;
    const double speed_mps = (b->translation() - a->translation()).norm() / 0.1;
    if (speed_mps > 2.0) relative_errors.push_back(std::abs(w->speed_mps - speed_mps) / speed_mps);
  }
  EXPECT_EQ(scans, 247u + 262u + 258u + 253u + 243u);
  ASSERT_GT(relative_errors.size(), 1000u);
  std::nth_element(relative_errors.begin(), relative_errors.begin() + relative_errors.size() / 2,
                   relative_errors.end());
  // The median disagreement, wheel radius and slip included, is well under 2 % (measured: see docs/datasets.md).
  std::printf("scene-0061: median |wheel speed - reference speed| / reference speed = %.4f over %zu samples\n",
              relative_errors[relative_errors.size() / 2], relative_errors.size());
  EXPECT_LT(relative_errors[relative_errors.size() / 2], 0.02);
}

}  // namespace
}  // namespace fleetslam
