#include "core/dataset/doppler_eval.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/dataset/testing/nuscenes_fixture.h"
#include "core/radar/testing/simulated_radar.h"

namespace fleetslam {
namespace {

void Print(const char* name, const DopplerEvalReport& r) {
  std::printf("[%s] %s %s: cycles %d valid %d (%.3f) | speed rmse %.3f m/s (long %.3f, lat %.3f, max %.3f, e/sigma %.2f)"
              " | yaw rate rmse %.3f deg/s (max %.3f, e/sigma %.2f) | distance radar %.2f m truth %.2f m\n", name, r.scene_name.c_str(),
              DopplerCycleModeName(r.cycle_mode), r.num_cycles, r.num_valid_cycles, r.valid_cycle_fraction,
              r.speed_rmse_mps, r.longitudinal_rmse_mps, r.lateral_rmse_mps, r.speed_max_abs_error_mps,
              r.speed_error_over_sigma_rms, r.yaw_rate_rmse_dps, r.yaw_rate_max_abs_error_dps,
              r.yaw_rate_error_over_sigma_rms, r.distance_radar_m, r.distance_truth_m);
  const LabelScore& d = r.doppler_labels;
  std::printf("  dynamic (<= range) P %.3f R %.3f (TP %d FP %d FN %d TN %d) | clustered P %.3f R %.3f | all ranges P %.3f"
              " R %.3f | radially observable movers %d, recall %.3f | unknown truth %d, unlabelled %d\n",
              d.precision(), d.recall(), d.true_positives, d.false_positives, d.false_negatives, d.true_negatives,
              r.clustered_labels.precision(), r.clustered_labels.recall(), r.doppler_labels_all_ranges.precision(),
              r.doppler_labels_all_ranges.recall(), r.radially_observable_moving, r.dynamic_recall_radially_observable,
              r.detections_unknown_truth, r.detections_unlabelled);
  std::printf("  filter:");
  for (int i = 0; i < kNumRejectReasons; ++i) {
    if (r.filter_counts.by_reason[i]) {
      std::printf(" %s=%d", RejectReasonName(static_cast<RejectReason>(i)), r.filter_counts.by_reason[i]);
    }
  }
  std::printf(" (input %d)\n", r.filter_counts.input);
}

// A scene made of the simulated rig: poses of a vehicle driving at 6 m/s and turning at 0.1 rad/s, static
// clutter, and one annotated car crossing at 8 m/s. Everything the evaluation needs, nothing from disk.
NuScenesScene SyntheticScene() {
  std::mt19937 rng(1);
  NuScenesScene scene;
  scene.sensor_data.scene_name = "synthetic";
  scene.sensor_data.rig = testing::NuScenesLikeRig();
  EgoVelocity ego;
  ego.velocity_vehicle_mps = Eigen::Vector2d(6.0, 0.0);
  ego.yaw_rate_radps = 0.1;
  for (int k = 0; k <= 500; ++k) {  // ego poses every 10 ms over 5 s
    const Rigid2d T = MotionOver(ego, 0.01 * k);
    NuScenesEgoPose p;
    p.stamp_ns = SecondsToNanos(0.01 * k);
    p.T_global_vehicle = Eigen::Translation3d(T.x_m(), T.y_m(), 0.0) * Eigen::AngleAxisd(T.yaw_rad(), Eigen::Vector3d::UnitZ());
    scene.ground_truth.ego_poses.push_back(p);
  }
  std::vector<Eigen::Vector2d> clutter;
  for (const auto& t : testing::RandomStaticPoints(250, &rng)) clutter.push_back(t.position_vehicle_m);
  const Eigen::Vector2d car_velocity(0.0, -8.0);
  for (int s = 1; s <= 8; ++s) {
    const double t_sample = 0.5 * s;
    NuScenesSample sample{"s" + std::to_string(s), SecondsToNanos(t_sample), {}};
    const Eigen::Vector2d car_center = Eigen::Vector2d(30.0, 20.0) + car_velocity * t_sample;
    NuScenesBox box;
    box.instance_token = "car";
    box.category = "vehicle.car";
    box.sample_token = sample.token;
    box.stamp_ns = sample.stamp_ns;
    box.center_global_m = Eigen::Vector3d(car_center.x(), car_center.y(), 0.8);
    box.size_m = Eigen::Vector3d(1.8, 4.5, 1.5);
    box.yaw_global_rad = -kPi / 2;
    box.velocity_global_mps = car_velocity;
    scene.ground_truth.boxes.push_back(box);
    for (size_t i = 0; i < scene.sensor_data.rig.radars.size(); ++i) {
      const double t = t_sample + 0.01 * static_cast<double>(i) - 0.02;  // asynchronous radars
      const Rigid2d T_global_vehicle = MotionOver(ego, t);
      const Rigid2d T_vehicle_global = T_global_vehicle.inverse();
      std::vector<testing::SimTarget> targets;
      for (const Eigen::Vector2d& p : clutter) targets.push_back({T_vehicle_global * p});
      const Eigen::Vector2d car = car_center + car_velocity * (t - t_sample);
      for (double d : {-1.5, 0.0, 1.5}) {
        targets.push_back({T_vehicle_global * (car + Eigen::Vector2d(0.0, d)), T_vehicle_global.rotation() * car_velocity});
      }
      SensorRig one;
      one.radars = {scene.sensor_data.rig.radars[i]};
      NuScenesRadarSweep sweep;
      sweep.channel = one.radars[0].sensor_id;
      sweep.stamp_ns = SecondsToNanos(t);
      sweep.sample_token = sample.token;
      sweep.scan = testing::Observe(one, ego, targets, 0.05, &rng).front();
      sample.sweep_indices.push_back(static_cast<int>(scene.sensor_data.sweeps.size()));
      scene.sensor_data.sweeps.push_back(sweep);
      NuScenesEgoPose pose;
      pose.stamp_ns = sweep.stamp_ns;
      pose.T_global_vehicle = Eigen::Translation3d(T_global_vehicle.x_m(), T_global_vehicle.y_m(), 0.0) *
                              Eigen::AngleAxisd(T_global_vehicle.yaw_rad(), Eigen::Vector3d::UnitZ());
      scene.ground_truth.sweep_ego_poses.push_back(pose);
    }
    scene.sensor_data.samples.push_back(sample);
  }
  return scene;
}

TEST(DopplerEvalTest, SyntheticSceneScoresNearPerfect) {
  const NuScenesScene scene = SyntheticScene();
  const StatusOr<DopplerEvalReport> r = EvaluateDoppler(scene, DopplerEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  Print("synthetic", *r);
  EXPECT_EQ(r->num_cycles, 8);
  EXPECT_EQ(r->valid_cycle_fraction, 1.0);
  EXPECT_LT(r->speed_rmse_mps, 0.02);
  EXPECT_LT(r->yaw_rate_rmse_dps, 0.3);
  EXPECT_GT(r->doppler_labels.true_positives, 10);
  EXPECT_GT(r->dynamic_precision, 0.95);
  EXPECT_GT(r->dynamic_recall, 0.95);
  DopplerEvalOptions bad;
  bad.box_margin_m = -1.0;
  EXPECT_EQ(EvaluateDoppler(scene, bad).status().code(), StatusCode::kInvalidArgument);
}

class DopplerEvalRealDataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = testing::RealScene0523Path();
    FLEETSLAM_REQUIRE_SHARED_DATA(path);
    StatusOr<NuScenesScene> scene = ReadNuScenesScene(path);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    scene_ = std::move(*scene);
  }
  NuScenesScene scene_;
};

// The targets, asserted where the default configuration meets them on scene-0523 (see the report
// for the ones it does not meet: the Doppler-label precision within 50 m is 0.78).
TEST_F(DopplerEvalRealDataTest, AllRadarsPerSampleMeetsTheTargets) {
  const StatusOr<DopplerEvalReport> r = EvaluateDoppler(scene_, DopplerEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  Print("default", *r);
  EXPECT_GE(r->num_cycles, 38);
  EXPECT_GE(r->valid_cycle_fraction, 0.95);
  EXPECT_LT(r->speed_rmse_mps, 0.15);
  EXPECT_LT(r->yaw_rate_rmse_dps, 1.5);
  EXPECT_GT(r->dynamic_recall, 0.8);
  EXPECT_GT(r->clustered_labels.precision(), 0.8);
  EXPECT_GT(r->clustered_labels.recall(), 0.8);
  RecordProperty("dynamic_precision", std::to_string(r->dynamic_precision));
}

// One cycle per radar scan, the alternative the headline is compared with. Bounds: the figures recorded in
// docs/radar-frontend.md ("Per radar scan"), errors 5 % above them and fractions 0.01 below. The sensitivity to
// the other choices the issue leaves open (box margin, fixed threshold, pdh0, ground-truth window) has no
// recorded figure to hold: bench/doppler_eval_bench prints it.
TEST_F(DopplerEvalRealDataTest, PerRadarScanMatchesTheRecordedFigures) {
  DopplerEvalOptions per_radar;
  per_radar.cycle_mode = DopplerCycleMode::kPerRadarScan;
  const StatusOr<DopplerEvalReport> r = EvaluateDoppler(scene_, per_radar);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  Print("per radar scan", *r);
  EXPECT_EQ(r->num_cycles, 190);
  EXPECT_GT(r->valid_cycle_fraction, 0.605 - 0.01);  // 115 of 190
  EXPECT_LT(r->speed_rmse_mps, 1.05 * 0.151);
  EXPECT_LT(r->yaw_rate_rmse_dps, 1.05 * 5.05);
  EXPECT_GT(r->clustered_labels.precision(), 0.935 - 0.01);
  EXPECT_GT(r->clustered_labels.recall(), 0.729 - 0.01);
}

}  // namespace
}  // namespace fleetslam
