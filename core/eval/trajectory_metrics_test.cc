#include "core/eval/trajectory_metrics.h"

#include <gtest/gtest.h>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

// A straight 200 m drive at 10 m/s sampled at 10 Hz.
std::vector<StampedPose2d> Straight() {
  std::vector<StampedPose2d> t;
  for (int i = 0; i <= 200; ++i) t.push_back({SecondsToNanos(0.1 * i), Rigid2d({1.0 * i, 0.0}, 0.0)});
  return t;
}

TEST(TrajectoryMetricsTest, IdenticalTrajectoriesScoreZero) {
  const auto m = EvaluateTrajectory(Straight(), Straight(), {});
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m->world_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m->rpe_trans_m, 0.0, 1e-9);
  ASSERT_TRUE(m->drift_pct.has_value());
  EXPECT_NEAR(*m->drift_pct, 0.0, 1e-9);
  EXPECT_EQ(m->drift_note, "");
  EXPECT_EQ(m->matched_poses, 201u);
}

TEST(TrajectoryMetricsTest, ARigidlyMovedEstimateAlignsToZeroAte) {
  auto est = Straight();
  const Rigid2d T({50.0, -20.0}, 0.7);
  for (auto& p : est) p.T_world_vehicle = T * p.T_world_vehicle;
  const auto m = EvaluateTrajectory(Straight(), est, {});
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->ate_rmse_m, 0.0, 1e-6);
  EXPECT_GT(m->world_rmse_m, 50.0);  // unaligned, the move is all error
  EXPECT_NEAR(m->T_reference_estimate.yaw_rad(), -0.7, 1e-9);
  EXPECT_NEAR(m->rpe_trans_m, 0.0, 1e-6);
}

TEST(TrajectoryMetricsTest, ScaleErrorGivesKnownDriftAndRpe) {
  // Odometry 2 % long: every 100 m segment is 2 m too long, every 1 s step (10 m) 0.2 m too long.
  auto est = Straight();
  for (auto& p : est) p.T_world_vehicle = Rigid2d(1.02 * p.T_world_vehicle.translation(), 0.0);
  const auto m = EvaluateTrajectory(Straight(), est, {});
  ASSERT_TRUE(m.ok());
  ASSERT_TRUE(m->drift_pct.has_value());
  EXPECT_NEAR(*m->drift_pct, 2.0, 1e-6);
  EXPECT_NEAR(m->rpe_trans_m, 0.2, 1e-6);
  // After the best alignment the residual is the spread about the centre: 2 % of a uniform 0..200 m
  // distribution's standard deviation (200 / sqrt(12) m) — about 1.15 m.
  EXPECT_NEAR(m->ate_rmse_m, 0.02 * 200.0 / std::sqrt(12.0), 0.02);
}

// KITTI-style: every segment of every length the drive allows (100 and 200 m of a 200 m drive), averaged.
TEST(TrajectoryMetricsTest, SegmentDriftAveragesEveryLengthTheDriveAllows) {
  auto est = Straight();
  for (auto& p : est) p.T_world_vehicle = Rigid2d(1.02 * p.T_world_vehicle.translation(), 0.0);
  const auto m = EvaluateTrajectory(Straight(), est, {});
  ASSERT_TRUE(m.ok());
  ASSERT_TRUE(m->segment_drift_pct.has_value());
  EXPECT_NEAR(*m->segment_drift_pct, 2.0, 1e-6);  // a scale error is the same fraction of every length
  EXPECT_EQ(m->segment_drift_lengths_m, (std::vector<double>{100.0, 200.0}));
  EXPECT_EQ(m->segment_drift_segments, 11u + 1u);  // every 10th start: 0..100 m for 100 m, 0 for 200 m

  // A heading error that grows with distance costs longer segments more: a 0.1 deg/m yaw drift.
  std::vector<StampedPose2d> curved;
  Rigid2d pose;
  for (int i = 0; i <= 200; ++i) {
    curved.push_back({SecondsToNanos(0.1 * i), pose});
    pose = pose * Rigid2d({1.0, 0.0}, 0.1 * kPi / 180.0);
  }
  const auto c = EvaluateTrajectory(Straight(), curved, {});
  ASSERT_TRUE(c.ok());
  ASSERT_TRUE(c->segment_drift_pct.has_value() && c->drift_pct.has_value());
  // 100 m: chord deviation of a 10 deg arc, about 8.7 m; 200 m: about 34.7 m, so the average of 11 + 1
  // segments lies above the 100 m figure.
  EXPECT_NEAR(*c->drift_pct, 8.7, 0.1);
  EXPECT_NEAR(*c->segment_drift_pct, (11.0 * *c->drift_pct + 17.3) / 12.0, 0.2);
  EXPECT_NEAR(*c->segment_drift_rot_deg_per_100m, 10.0, 1e-6);

  TrajectoryMetricsOptions only_long;
  only_long.segment_lengths_m = {400.0};
  const auto none = EvaluateTrajectory(Straight(), est, only_long);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->segment_drift_pct.has_value());
  EXPECT_EQ(none->segment_drift_segments, 0u);
}

// A drive shorter than one segment has no drift (not 0 %): it says why, and a shorter segment gives one.
TEST(TrajectoryMetricsTest, ADriveShorterThanOneSegmentHasNoDrift) {
  std::vector<StampedPose2d> ref = Straight(), est = Straight();
  ref.resize(81);  // 80 m
  est.resize(81);
  for (auto& p : est) p.T_world_vehicle = Rigid2d(1.02 * p.T_world_vehicle.translation(), 0.0);
  const auto m = EvaluateTrajectory(ref, est, {});
  ASSERT_TRUE(m.ok());
  EXPECT_FALSE(m->drift_pct.has_value());
  EXPECT_FALSE(m->drift_rot_deg_per_100m.has_value());
  EXPECT_EQ(m->drift_segments, 0u);
  EXPECT_NEAR(m->reference_length_m, 80.0, 1e-9);
  EXPECT_EQ(m->drift_note, "the drive (80.0 m along the reference) is shorter than one 100 m segment");
  TrajectoryMetricsOptions short_segments;
  short_segments.segment_m = 50.0;
  const auto s = EvaluateTrajectory(ref, est, short_segments);
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->drift_pct.has_value());
  EXPECT_NEAR(*s->drift_pct, 2.0, 1e-6);
  EXPECT_NEAR(*s->drift_rot_deg_per_100m, 0.0, 1e-9);
  EXPECT_EQ(s->drift_note, "");
}

TEST(TrajectoryMetricsTest, InterpolatesAndRejectsDisjointTrajectories) {
  const auto ref = Straight();
  const auto mid = InterpolatePose(ref, SecondsToNanos(0.05), 0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x_m(), 0.5, 1e-9);
  std::vector<StampedPose2d> later = {{SecondsToNanos(100.0), Rigid2d()}, {SecondsToNanos(101.0), Rigid2d()}};
  EXPECT_EQ(EvaluateTrajectory(ref, later, {}).status().code(), StatusCode::kInvalidArgument);
}

TEST(TrajectoryMetricsTest, YawInterpolationTakesTheShortArc) {
  const std::vector<StampedPose2d> t = {{0, Rigid2d({0, 0}, kPi - 0.1)}, {100, Rigid2d({0, 0}, -kPi + 0.1)}};
  EXPECT_NEAR(std::abs(InterpolatePose(t, 50, 1.0)->yaw_rad()), kPi, 1e-9);
}

// A map built 0.8 m off (its own error): a localisation that reproduces the map's offset is right relative
// to the map (error 0) though 0.8 m off in the world; one at the truth is 0.8 m off relative to the map.
TEST(TrajectoryMetricsTest, MapRelativeErrorIsMeasuredAgainstWhereTheMapPutsTheTruth) {
  const Rigid2d map_error({0.0, 0.8}, 0.0);
  std::vector<StampedPose2d> map_estimate = Straight();
  for (auto& p : map_estimate) p.T_world_vehicle = map_error * p.T_world_vehicle;
  std::vector<StampedPose2d> second = Straight();  // the second drive along the same road, 30 s later
  for (auto& p : second) p.stamp_ns += SecondsToNanos(30.0);
  std::vector<StampedPose2d> in_map = second;
  for (auto& p : in_map) p.T_world_vehicle = map_error * p.T_world_vehicle;
  const auto consistent = EvaluateMapRelative(second, in_map, Straight(), map_estimate, {});
  ASSERT_TRUE(consistent.ok()) << consistent.status().ToString();
  EXPECT_NEAR(consistent->rmse_m, 0.0, 1e-9);
  EXPECT_EQ(consistent->compared_poses, second.size());
  const auto at_truth = EvaluateMapRelative(second, second, Straight(), map_estimate, {});
  ASSERT_TRUE(at_truth.ok());
  EXPECT_NEAR(at_truth->rmse_m, 0.8, 1e-9);
  EXPECT_NEAR(EvaluateTrajectory(second, in_map, {})->world_rmse_m, 0.8, 1e-9);
  // A drive elsewhere cannot be compared.
  std::vector<StampedPose2d> elsewhere = second;
  for (auto& p : elsewhere) p.T_world_vehicle = Rigid2d({0.0, 100.0}, 0.0) * p.T_world_vehicle;
  EXPECT_EQ(EvaluateMapRelative(elsewhere, elsewhere, Straight(), map_estimate, {}).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace fleetslam
