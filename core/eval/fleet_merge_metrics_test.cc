#include "core/eval/fleet_merge_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

// Two drives of 20 s at 10 Hz that are not straight (so each fit is well determined): a on an arc of 20 m
// radius about the origin, b along a gentle S further east.
std::vector<StampedPose2d> DriveA() {
  std::vector<StampedPose2d> t;
  for (int i = 0; i <= 200; ++i) {
    const double phi = 0.01 * i;
    t.push_back({SecondsToNanos(0.1 * i), Rigid2d({20.0 * std::cos(phi), 20.0 * std::sin(phi)}, phi + 0.5 * kPi)});
  }
  return t;
}

std::vector<StampedPose2d> DriveB() {
  std::vector<StampedPose2d> t;
  for (int i = 0; i <= 200; ++i) {
    const double x = 40.0 + 0.2 * i;
    t.push_back({SecondsToNanos(0.1 * i), Rigid2d({x, 5.0 * std::sin(0.05 * i)}, 0.1 * std::cos(0.05 * i))});
  }
  return t;
}

// `truth` as a run would estimate it: every pose moved by T (estimate = T * truth).
std::vector<StampedPose2d> Moved(const Rigid2d& T, std::vector<StampedPose2d> truth) {
  for (StampedPose2d& p : truth) p.T_world_vehicle = T * p.T_world_vehicle;
  return truth;
}

std::vector<FleetMergeVehicle> Fleet(const Rigid2d& T_a, const Rigid2d& T_b) {
  return {{"veh-a", DriveA(), Moved(T_a, DriveA()), std::nullopt},
          {"veh-b", DriveB(), Moved(T_b, DriveB()), std::nullopt}};
}

Eigen::Vector2d Centroid(const std::vector<StampedPose2d>& a, const std::vector<StampedPose2d>& b) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : a) c += p.T_world_vehicle.translation();
  for (const auto& p : b) c += p.T_world_vehicle.translation();
  return c / static_cast<double>(a.size() + b.size());
}

TEST(FleetMergeMetricsTest, OneCommonTransformIsNoError) {
  const Rigid2d G({123.0, -45.0}, 2.1);  // the map's frame, unknown to everybody
  const auto m = EvaluateFleetMerge(Fleet(G, G));
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->pairs.size(), 1u);
  EXPECT_EQ(m->pairs[0].vehicle_a, "veh-a");
  EXPECT_EQ(m->pairs[0].vehicle_b, "veh-b");
  EXPECT_NEAR(m->pairs[0].translation_error_m, 0.0, 1e-9);
  EXPECT_NEAR(m->pairs[0].orientation_error_deg, 0.0, 1e-9);
  EXPECT_NEAR(m->fleet_ate_rmse_m, 0.0, 1e-9);
  ASSERT_EQ(m->vehicles.size(), 2u);
  EXPECT_EQ(m->vehicles[0].poses_used, 201u);
  EXPECT_EQ(m->poses_used, 402u);
  EXPECT_NEAR(m->vehicles[0].ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m->vehicles[1].T_reference_estimate.yaw_rad(), -2.1, 1e-9);  // A_v = G^-1
  // Nothing is known about the merges.
  EXPECT_FALSE(m->pairs[0].merged.has_value());
  EXPECT_FALSE(m->pairs[0].merge_data_time_s.has_value());
  EXPECT_FALSE(m->pairs[0].merge_compute_ms.has_value());
  EXPECT_FALSE(m->all_merged);
}

// b's estimate 1 m off along x against a's: 1 m and 0 deg, whatever common transform is on top of it.
TEST(FleetMergeMetricsTest, APureTranslationOffsetIsItsLength) {
  const Rigid2d G({-7.0, 30.0}, -0.8);
  const auto m = EvaluateFleetMerge(Fleet(G, G * Rigid2d({1.0, 0.0}, 0.0)));
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_NEAR(m->pairs[0].translation_error_m, 1.0, 1e-9);
  EXPECT_NEAR(m->pairs[0].orientation_error_deg, 0.0, 1e-9);
  EXPECT_NEAR(m->vehicles[0].ate_rmse_m, 0.0, 1e-9);  // each vehicle on its own is perfect
  EXPECT_NEAR(m->vehicles[1].ate_rmse_m, 0.0, 1e-9);
  EXPECT_GT(m->fleet_ate_rmse_m, 0.1);  // together they are not
  EXPECT_LT(m->fleet_ate_rmse_m, 1.0);
}

// b's estimate turned by 2 deg about a point p: E is that rotation's inverse, which moves the centroid c of both
// estimates by 2 |c - p| sin(1 deg).
TEST(FleetMergeMetricsTest, ARotationAboutAPointMovesTheCentroid) {
  const Eigen::Vector2d p(10.0, -5.0);
  const double angle = 2.0 * kPi / 180.0;
  const Rigid2d R_p = Rigid2d(p, 0.0) * Rigid2d({0.0, 0.0}, angle) * Rigid2d(-p, 0.0);
  const std::vector<FleetMergeVehicle> fleet = Fleet(Rigid2d(), R_p);
  const Eigen::Vector2d c = Centroid(fleet[0].estimate, fleet[1].estimate);
  const double expected_m = 2.0 * (c - p).norm() * std::sin(0.5 * angle);
  const auto m = EvaluateFleetMerge(fleet);
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_NEAR(m->pairs[0].translation_error_m, expected_m, 1e-9);
  EXPECT_NEAR(m->pairs[0].orientation_error_deg, 2.0, 1e-9);
  EXPECT_GT(expected_m, 0.5);  // c is some 30 m from p
  EXPECT_GT(m->fleet_ate_rmse_m, 0.0);
  // The error does not depend on the frames' origin: the same fleet moved as a whole scores the same.
  const Rigid2d G({500.0, 200.0}, 1.0);
  const auto moved = EvaluateFleetMerge(Fleet(G, G * R_p));
  ASSERT_TRUE(moved.ok());
  EXPECT_NEAR(moved->pairs[0].translation_error_m, expected_m, 1e-9);
  EXPECT_NEAR(moved->pairs[0].orientation_error_deg, 2.0, 1e-9);
  EXPECT_NEAR(moved->fleet_ate_rmse_m, m->fleet_ate_rmse_m, 1e-9);
}

// Estimates between truth samples use the interpolated truth; those outside its span are skipped.
TEST(FleetMergeMetricsTest, AssociatesByStampAndSkipsEstimatesOutsideTheTruth) {
  std::vector<FleetMergeVehicle> fleet = Fleet(Rigid2d(), Rigid2d());
  std::vector<StampedPose2d> every_other;  // truth at 5 Hz; estimates stay at 10 Hz
  for (std::size_t i = 0; i < fleet[1].reference.size(); i += 2) every_other.push_back(fleet[1].reference[i]);
  fleet[1].reference = every_other;
  fleet[1].estimate.push_back({SecondsToNanos(30.0), Rigid2d({1000.0, 0.0}, 0.0)});  // after the truth ends
  const auto m = EvaluateFleetMerge(fleet);
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->vehicles[1].poses_used, 201u);
  EXPECT_LT(m->vehicles[1].ate_rmse_m, 0.01);  // an S between 5 Hz samples: linear interpolation is close
  EXPECT_LT(m->pairs[0].translation_error_m, 0.01);
}

TEST(FleetMergeMetricsTest, NeedsThreeAssociatedPosesPerVehicle) {
  std::vector<FleetMergeVehicle> fleet = Fleet(Rigid2d(), Rigid2d());
  fleet[1].estimate.resize(2);
  const auto m = EvaluateFleetMerge(fleet);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("veh-b"), std::string::npos) << m.status().message();
  EXPECT_FALSE(EvaluateFleetMerge({}).ok());
  fleet = Fleet(Rigid2d(), Rigid2d());
  fleet[1].vehicle_id = "veh-a";
  EXPECT_FALSE(EvaluateFleetMerge(fleet).ok());
}

TEST(FleetMergeMetricsTest, MergeStatesOfThePairs) {
  std::vector<FleetMergeVehicle> fleet = Fleet(Rigid2d(), Rigid2d());
  fleet.push_back({"veh-c", DriveB(), Moved(Rigid2d({0.0, 3.0}, 0.0), DriveB()), std::nullopt});
  VehicleMergeState root{true, "root", 0.0, 0, 0.0, 0.0};
  VehicleMergeState placed{true, "place_recognition", 41.3, 12, 85.2, 140.0};
  fleet[0].merge = placed;  // veh-a merged later than veh-b, the root
  fleet[1].merge = root;
  const auto m = EvaluateFleetMerge(fleet);  // veh-c unknown
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->pairs.size(), 3u);
  const FleetMergePairScore& ab = m->pairs[0];
  EXPECT_EQ(ab.vehicle_b, "veh-b");
  EXPECT_EQ(ab.merged, std::optional<bool>(true));
  EXPECT_EQ(ab.merge_data_time_s, std::optional<double>(41.3));
  EXPECT_EQ(ab.merge_compute_ms, std::optional<double>(85.2));
  EXPECT_FALSE(m->pairs[1].merged.has_value());  // veh-a, veh-c: c unknown
  EXPECT_FALSE(m->pairs[1].merge_data_time_s.has_value());
  EXPECT_FALSE(m->all_merged);
  EXPECT_NEAR(m->pairs[2].translation_error_m, 3.0, 1e-9);  // veh-b, veh-c

  fleet[2].merge = VehicleMergeState{false, "none", std::nullopt, 30, 90.0, 150.0};
  const auto n = EvaluateFleetMerge(fleet);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n->pairs[1].merged, std::optional<bool>(false));
  EXPECT_FALSE(n->pairs[1].merge_data_time_s.has_value());
  EXPECT_FALSE(n->pairs[1].merge_compute_ms.has_value());
  EXPECT_FALSE(n->all_merged);

  fleet[2].merge = VehicleMergeState{true, "place_recognition", 41.3, 3, 120.0, 130.0};
  const auto all = EvaluateFleetMerge(fleet);
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->all_merged);
  EXPECT_EQ(all->pairs[1].merge_compute_ms, std::optional<double>(120.0));  // merged at the same time: the larger
}

}  // namespace
}  // namespace fleetslam
