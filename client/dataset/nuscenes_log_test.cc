#include "client/dataset/nuscenes_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "client/log_file.h"
#include "core/dataset/nuscenes_pcd.h"
#include "core/dataset/testing/nuscenes_fixture.h"

namespace fleetslam {
namespace {

using testing::PcdPoint;

NuScenesEgoPose Pose(int64_t stamp_ns, double x_m, double yaw_rad, double pitch_rad) {
  NuScenesEgoPose p;
  p.stamp_ns = stamp_ns;
  p.T_global_vehicle = Eigen::Translation3d(x_m, 1600.0, 0.3) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY());
  return p;
}

// Two radars, two samples of one sweep each, PCD points with every field set (one with z != 0 and an
// invalid rms code), 3D ego poses, a moving box and one with unknown velocity.
NuScenesScene SmallScene() {
  NuScenesScene scene;
  NuScenesSensorData& data = scene.sensor_data;
  data.scene_name = "scene-test 1";
  data.rig.radars = {NuScenesRadarMount("RADAR_FRONT", {3.4, 0.0, 0.5}, Eigen::Quaterniond::Identity()),
                     NuScenesRadarMount("RADAR_BACK_LEFT", {-0.5, 1.0, 0.5},
                                        Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ())))};
  PcdPoint a;
  a.x = 20.5f; a.y = -3.25f; a.dyn_prop = 0; a.id = 17; a.rcs = 7.5f; a.vx = -5.5f; a.vy = 0.75f;
  a.vx_comp = 0.125f; a.vy_comp = -0.25f; a.is_quality_valid = 1; a.ambig_state = 3; a.x_rms = 19; a.y_rms = 20;
  a.invalid_state = 4; a.pdh0 = 2; a.vx_rms = 16; a.vy_rms = 3;
  PcdPoint b = a;
  b.x = 8.0f; b.y = 6.0f; b.z = 0.5f; b.id = -3; b.dyn_prop = 7; b.ambig_state = 4; b.invalid_state = 17;
  b.x_rms = 31; b.pdh0 = 7; b.is_quality_valid = 0;
  const int64_t t0 = 1'535'639'716'000'000'000;
  for (int k = 0; k < 2; ++k) {
    NuScenesSample sample{"sample-" + std::to_string(k), t0 + k * 500'000'000, {}};
    for (int r = 0; r < 2; ++r) {
      NuScenesRadarSweep sweep;
      sweep.channel = data.rig.radars[r].sensor_id;
      sweep.stamp_ns = sample.stamp_ns + r * 20'000'000;
      sweep.sample_token = sample.token;
      sweep.scan = *ParseNuScenesRadarPcd(testing::MakeRadarPcd(r == 0 ? std::vector<PcdPoint>{a, b} : std::vector<PcdPoint>{b}),
                                          sweep.channel, "test");
      sample.sweep_indices.push_back(static_cast<int>(data.sweeps.size()));
      data.sweeps.push_back(sweep);
      scene.ground_truth.sweep_ego_poses.push_back(Pose(sweep.stamp_ns, 600.0 + k + 0.1 * r, 0.3, 0.01));
    }
    data.samples.push_back(sample);
    NuScenesBox box;
    box.instance_token = k == 0 ? "bus" : "parked";
    box.category = "vehicle.bus.rigid";
    box.sample_token = sample.token;
    box.stamp_ns = sample.stamp_ns;
    box.center_global_m = Eigen::Vector3d(630.0, 1590.0, 1.5);
    box.size_m = Eigen::Vector3d(2.9, 11.0, 3.4);
    box.yaw_global_rad = -2.5;
    if (k == 0) box.velocity_global_mps = Eigen::Vector2d(-4.0, 2.5);
    scene.ground_truth.boxes.push_back(box);
  }
  for (int i = 0; i < 30; ++i) scene.ground_truth.ego_poses.push_back(Pose(t0 + i * 50'000'000, 600.0 + 0.1 * i, 0.3, 0.01 * i));
  return scene;
}

StatusOr<NuScenesScene> RoundTripThroughFile(const NuScenesLog& log) {
  const std::string path = (testing::FreshTempDir("fleetslam_nuscenes_log_test") / "scene.log").string();
  auto writer = LogWriter::Create(path, log.header);
  if (!writer.ok()) return writer.status();
  for (const v1::LogRecord& r : log.records) FLEETSLAM_RETURN_IF_ERROR((*writer)->Append(r));
  FLEETSLAM_RETURN_IF_ERROR((*writer)->Close());
  return ReadNuScenesSceneFromLog(path);
}

void ExpectSamePose(const NuScenesEgoPose& a, const NuScenesEgoPose& b) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_TRUE(a.T_global_vehicle.isApprox(b.T_global_vehicle, 1e-12));
}

TEST(NuScenesLogTest, VehicleIdIsAValidIdentifier) {
  EXPECT_EQ(NuScenesVehicleId("scene-0523"), "nuscenes-scene-0523");
  EXPECT_EQ(NuScenesVehicleId("scene 1/2"), "nuscenes-scene-1-2");
  EXPECT_EQ(NuScenesVehicleId(std::string(100, 'x')).size(), 64u);
}

TEST(NuScenesLogTest, RecordsCarrySensorDataAndCycleIdsOnly) {
  const NuScenesScene scene = SmallScene();
  const StatusOr<NuScenesLog> log = NuScenesSceneToLog(scene);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->invalid_records, 0);
  ASSERT_EQ(log->header.vehicles_size(), 1);
  const v1::Vehicle& vehicle = log->header.vehicles(0);
  EXPECT_EQ(vehicle.vehicle_id(), "nuscenes-scene-test-1");
  ASSERT_EQ(vehicle.rig().radars_size(), 2);
  EXPECT_EQ(vehicle.rig().radars(1).model(), v1::RADAR_MODEL_CONTINENTAL_ARS408);
  EXPECT_NEAR(vehicle.rig().radars(1).t_vehicle_sensor().translation_m().y(), 1.0, 1e-12);
  EXPECT_FALSE(log->header.has_geodetic_origin());  // unknown for nuScenes extracts
  ASSERT_EQ(log->records.size(), 4u);
  for (size_t i = 0; i < log->records.size(); ++i) {
    const v1::LogRecord& r = log->records[i];
    EXPECT_EQ(r.vehicle_id(), vehicle.vehicle_id());
    EXPECT_EQ(r.message().seq(), i + 1);
    EXPECT_EQ(r.message().stamp_ns(), scene.sensor_data.sweeps[i].stamp_ns);
    EXPECT_EQ(r.cycle_id(), scene.sensor_data.sweeps[i].sample_token);
    EXPECT_TRUE(r.message().has_radar_scan());
  }
  // The invalid rms code is "not reported" (0) on the wire, where NaN is rejected.
  EXPECT_EQ(log->records[0].message().radar_scan().detections(1).ars408().x_rms_m(), 0.0);
  const v1::EvaluationTruth& truth = log->header.ground_truth();
  EXPECT_EQ(truth.dataset(), "nuscenes");
  EXPECT_EQ(truth.scene(), "scene-test 1");
  EXPECT_EQ(truth.vehicle_id(), vehicle.vehicle_id());
  EXPECT_EQ(truth.ego_poses_size(), 30);
  EXPECT_EQ(truth.measurement_poses_size(), 4);
  EXPECT_EQ(truth.cycles_size(), 2);
  EXPECT_EQ(truth.boxes_size(), 2);
}

TEST(NuScenesLogTest, RoundTripPreservesFieldsGroundTruthAndCycles) {
  const NuScenesScene in = SmallScene();
  const StatusOr<NuScenesLog> log = NuScenesSceneToLog(in);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const StatusOr<NuScenesScene> out = RoundTripThroughFile(*log);
  ASSERT_TRUE(out.ok()) << out.status().ToString();

  EXPECT_EQ(out->sensor_data.scene_name, in.sensor_data.scene_name);
  ASSERT_EQ(out->sensor_data.rig.radars.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const RadarMount &a = in.sensor_data.rig.radars[i], &b = out->sensor_data.rig.radars[i];
    EXPECT_EQ(a.sensor_id, b.sensor_id);
    EXPECT_EQ(a.model, b.model);
    EXPECT_TRUE(a.T_vehicle_sensor.isApprox(b.T_vehicle_sensor, 1e-12));
    EXPECT_EQ(a.azimuth_fov_rad, b.azimuth_fov_rad);
    EXPECT_EQ(a.max_range_m, b.max_range_m);
  }
  ASSERT_EQ(out->sensor_data.sweeps.size(), in.sensor_data.sweeps.size());
  for (size_t s = 0; s < in.sensor_data.sweeps.size(); ++s) {
    const NuScenesRadarSweep &a = in.sensor_data.sweeps[s], &b = out->sensor_data.sweeps[s];
    EXPECT_EQ(a.channel, b.channel);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_EQ(a.sample_token, b.sample_token);
    ASSERT_EQ(a.scan.detections.size(), b.scan.detections.size());
    for (size_t j = 0; j < a.scan.detections.size(); ++j) {
      const RadarDetection &x = a.scan.detections[j], &y = b.scan.detections[j];
      EXPECT_EQ(x.range_m, y.range_m);
      EXPECT_EQ(x.azimuth_rad, y.azimuth_rad);
      EXPECT_EQ(x.elevation_rad, y.elevation_rad);  // z of the PCD
      EXPECT_EQ(x.range_rate_mps, y.range_rate_mps);
      EXPECT_EQ(x.rcs_dbsm, y.rcs_dbsm);
      ASSERT_TRUE(y.ars408.has_value());
      const Ars408Cluster &p = *x.ars408, &q = *y.ars408;
      EXPECT_EQ(p.cluster_id, q.cluster_id);
      EXPECT_EQ(p.dyn_prop, q.dyn_prop);
      EXPECT_EQ(p.ambig_state, q.ambig_state);
      EXPECT_EQ(p.invalid_state, q.invalid_state);
      EXPECT_EQ(p.is_quality_valid, q.is_quality_valid);
      EXPECT_EQ(p.pdh0, q.pdh0);
      EXPECT_EQ(std::isnan(p.x_rms_m) ? 0.0 : p.x_rms_m, q.x_rms_m);  // NaN (invalid code) -> 0
      EXPECT_EQ(p.y_rms_m, q.y_rms_m);
      EXPECT_EQ(p.vx_rms_mps, q.vx_rms_mps);
      EXPECT_EQ(p.vy_rms_mps, q.vy_rms_mps);
      EXPECT_EQ(p.vx_mps, q.vx_mps);
      EXPECT_EQ(p.vy_mps, q.vy_mps);
      EXPECT_EQ(p.vx_comp_mps, q.vx_comp_mps);
      EXPECT_EQ(p.vy_comp_mps, q.vy_comp_mps);
    }
  }
  ASSERT_EQ(out->sensor_data.samples.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(out->sensor_data.samples[k].token, in.sensor_data.samples[k].token);
    EXPECT_EQ(out->sensor_data.samples[k].stamp_ns, in.sensor_data.samples[k].stamp_ns);
    EXPECT_EQ(out->sensor_data.samples[k].sweep_indices, in.sensor_data.samples[k].sweep_indices);
  }
  const NuScenesGroundTruth &gi = in.ground_truth, &go = out->ground_truth;
  ASSERT_EQ(go.ego_poses.size(), gi.ego_poses.size());
  for (size_t i = 0; i < gi.ego_poses.size(); ++i) ExpectSamePose(gi.ego_poses[i], go.ego_poses[i]);
  ASSERT_EQ(go.sweep_ego_poses.size(), gi.sweep_ego_poses.size());
  for (size_t i = 0; i < gi.sweep_ego_poses.size(); ++i) ExpectSamePose(gi.sweep_ego_poses[i], go.sweep_ego_poses[i]);
  ASSERT_EQ(go.boxes.size(), gi.boxes.size());
  for (size_t i = 0; i < gi.boxes.size(); ++i) {
    const NuScenesBox &a = gi.boxes[i], &b = go.boxes[i];
    EXPECT_EQ(a.instance_token, b.instance_token);
    EXPECT_EQ(a.category, b.category);
    EXPECT_EQ(a.sample_token, b.sample_token);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_EQ(a.center_global_m, b.center_global_m);
    EXPECT_EQ(a.size_m, b.size_m);
    EXPECT_EQ(a.yaw_global_rad, b.yaw_global_rad);
    EXPECT_EQ(a.velocity_global_mps, b.velocity_global_mps);
  }
  EXPECT_FALSE(go.boxes[1].velocity_global_mps.has_value());
}

TEST(NuScenesLogTest, CountsRecordsAServerWouldReject) {
  NuScenesScene scene = SmallScene();
  scene.sensor_data.sweeps[2].scan.detections[0].range_m = 400.0;  // beyond the mount's 300 m
  const StatusOr<NuScenesLog> log = NuScenesSceneToLog(scene);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->invalid_records, 1);
  ASSERT_EQ(log->invalid_record_messages.size(), 1u);
  EXPECT_NE(log->invalid_record_messages[0].find("(seq 3): radar_scan.detections[0].range_m"), std::string::npos)
      << log->invalid_record_messages[0];
}

TEST(NuScenesLogTest, RejectsLogsWithoutGroundTruthOrWithUnknownCycles) {
  const StatusOr<NuScenesLog> log = NuScenesSceneToLog(SmallScene());
  ASSERT_TRUE(log.ok());
  v1::LogHeader no_truth = log->header;
  no_truth.clear_ground_truth();
  const auto missing = NuScenesSceneFromLog(no_truth, log->records);
  EXPECT_EQ(missing.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(missing.status().message().find("LogHeader.ground_truth"), std::string::npos);

  std::vector<v1::LogRecord> records = log->records;
  records[1].set_cycle_id("nope");
  const auto unknown = NuScenesSceneFromLog(log->header, records);
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unknown.status().message().find("record 1 (seq 2): cycle_id \"nope\""), std::string::npos)
      << unknown.status().ToString();

  v1::LogHeader no_pose = log->header;
  no_pose.mutable_ground_truth()->mutable_measurement_poses()->RemoveLast();
  // A scan measured outside the reference's span (whole drives) is left out of the evaluation and counted.
  const auto without_pose = NuScenesSceneFromLog(no_pose, log->records);
  ASSERT_TRUE(without_pose.ok()) << without_pose.status().ToString();
  EXPECT_EQ(without_pose->ground_truth.sweeps_without_pose, 1);
  EXPECT_EQ(without_pose->sensor_data.sweeps.size(), log->records.size() - 1);
}

TEST(NuScenesLogTest, TumHasFullPoses) {
  const std::string tum = FormatTum3d({Pose(1'500'000'000'123'456'789, 600.0, 0.0, 0.0)});
  EXPECT_EQ(tum, "1500000000.123456789 600.000000 1600.000000 0.300000 0.000000000 0.000000000 0.000000000 1.000000000\n");
}

}  // namespace
}  // namespace fleetslam
