#include "client/dataset/recorded_drive_log.h"

#include <gtest/gtest.h>

#include "api/translate.h"
#include "core/common/math.h"

namespace fleetslam {
namespace {

RecordedDrive SmallDrive() {
  RecordedDrive drive;
  drive.dataset = "radarscenes";
  drive.scene = "105";
  drive.description = "a test drive";
  drive.label_scheme = "test: 11 static";
  drive.static_label = 11;
  RadarMount mount;
  mount.sensor_id = "radar1";
  mount.model = RadarModel::kGenericRadar;
  mount.azimuth_fov_rad = 2.4;
  mount.min_range_m = 0.5;
  mount.max_range_m = 100.0;
  mount.cycle_time_s = 0.075;
  mount.range_rms_m = 0.15;
  mount.azimuth_rms_rad = 0.01;
  mount.range_rate_rms_mps = 0.1;
  drive.rig.radars.push_back(mount);
  RadarScan scan;
  scan.sensor_id = "radar1";
  for (const double range_m : {10.0, 20.0}) {
    RadarDetection d;
    d.range_m = range_m;
    d.azimuth_rad = 0.1;
    d.range_rate_mps = -1.0;
    scan.detections.push_back(d);
  }
  drive.messages.push_back({1'000'000'000, WheelSpeed{5.0}, {}});
  drive.messages.push_back({1'050'000'000, scan, {11, 3}});
  drive.messages.push_back({1'060'000'000, Imu{}, {}});
  for (int i = 0; i <= 2; ++i) {
    ReferencePose p;
    p.stamp_ns = 1'000'000'000 + i * 100'000'000;
    p.T_world_vehicle.translation() = Eigen::Vector3d(i * 1.0, 0.0, 0.0);
    drive.reference.push_back(p);
  }
  return drive;
}

TEST(RecordedDriveLogTest, MessagesBecomeRecordsAndTheTruthStaysInTheHeader) {
  const auto log = RecordedDriveToLog(SmallDrive());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->invalid_records, 0) << (log->invalid_record_messages.empty() ? "" : log->invalid_record_messages[0]);
  ASSERT_EQ(log->records.size(), 3u);
  EXPECT_EQ(log->radar_scans, 1u);
  EXPECT_EQ(log->detections, 2u);
  EXPECT_EQ(log->wheel_speeds, 1u);
  EXPECT_EQ(log->imus, 1u);
  EXPECT_EQ(log->labelled_moving, 1u);
  for (size_t i = 0; i < log->records.size(); ++i) {
    EXPECT_EQ(log->records[i].message().seq(), i + 1);
    EXPECT_EQ(log->records[i].vehicle_id(), "radarscenes-105");
  }
  EXPECT_TRUE(log->records[1].message().has_radar_scan());
  const v1::EvaluationTruth& truth = log->header.ground_truth();
  EXPECT_EQ(truth.vehicle_id(), "radarscenes-105");
  EXPECT_EQ(truth.ego_poses_size(), 3);
  ASSERT_EQ(truth.measurement_poses_size(), 1);
  EXPECT_EQ(truth.measurement_poses(0).seq(), 2u);
  EXPECT_NEAR(truth.measurement_poses(0).pose().t_world_vehicle().translation_m().x(), 0.5, 1e-12);
  ASSERT_EQ(truth.detection_labels_size(), 1);
  EXPECT_EQ(truth.detection_labels(0).seq(), 2u);
  ASSERT_EQ(truth.detection_labels(0).labels_size(), 2);
  EXPECT_EQ(truth.detection_labels(0).labels(1), 3);
  EXPECT_EQ(truth.label_scheme(), "test: 11 static");
  EXPECT_EQ(log->header.vehicles(0).rig().radars_size(), 1);
}

TEST(RecordedDriveLogTest, LabelsThatDoNotMatchTheDetectionsAreRefused) {
  RecordedDrive drive = SmallDrive();
  drive.messages[1].detection_labels = {11};
  const auto log = RecordedDriveToLog(drive);
  ASSERT_FALSE(log.ok());
  EXPECT_NE(log.status().message().find("1 labels for 2 detections"), std::string::npos) << log.status().message();
  drive = SmallDrive();
  std::swap(drive.messages[0], drive.messages[2]);
  EXPECT_FALSE(RecordedDriveToLog(drive).ok());
}

TEST(RecordedDriveLogTest, RecordsTheServerWouldRejectAreCounted) {
  RecordedDrive drive = SmallDrive();
  std::get<RadarScan>(drive.messages[1].payload).detections[1].range_m = 500.0;  // beyond the mount
  const auto log = RecordedDriveToLog(drive);
  ASSERT_TRUE(log.ok());
  EXPECT_EQ(log->invalid_records, 1);
  ASSERT_EQ(log->invalid_record_messages.size(), 1u);
  EXPECT_NE(log->invalid_record_messages[0].find("seq 2"), std::string::npos) << log->invalid_record_messages[0];
}

TEST(RecordedDriveLogTest, TheReferenceIsATumTrajectory) {
  const std::string tum = FormatReferenceTum(SmallDrive().reference);
  EXPECT_EQ(tum.substr(0, tum.find('\n')),
            "1.000000000 0.000000 0.000000 0.000000 0.000000000 0.000000000 0.000000000 1.000000000");
}

}  // namespace
}  // namespace fleetslam
