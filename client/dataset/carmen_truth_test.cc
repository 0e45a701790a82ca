#include "client/dataset/carmen_truth.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "client/dataset/carmen_test_util.h"
#include "core/common/math.h"
#include "core/common/time.h"
#include "tools/sim/truth.h"

namespace fleetslam {
namespace {

StatusOr<CarmenConversion> TwoVehicles(bool unknown_frames) {
  CarmenOdometryOptions odometry;
  odometry.seed = 3;
  CarmenFleetOptions fleet;
  fleet.vehicles = 2;
  fleet.unknown_frames = unknown_frames;
  fleet.frames_seed = 9;
  return CarmenToLog(SyntheticCarmenLog(21), odometry, fleet);
}

// Written, then read back by the simulator's reader: the same poses in the CARMEN frame, whatever the log's
// header truth is in, and T_a_b at a's stamps.
TEST(CarmenTruthTest, WritesATruthFileThatTheSimulatorsReaderReads) {
  StatusOr<CarmenConversion> c = TwoVehicles(true);
  ASSERT_TRUE(c.ok()) << c.status().message();
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "carmen_truth_test.json";
  {
    std::ofstream f(path);
    f << FormatCarmenTruth(*c, "carmen-fleet", 3);
  }
  ASSERT_TRUE(sim::IsTruthFile(path.string()));
  StatusOr<sim::Truth> truth = sim::ReadTruth(path.string());
  ASSERT_TRUE(truth.ok()) << truth.status().message();
  EXPECT_EQ(truth->scenario, "carmen-fleet");
  EXPECT_EQ(truth->seed, 3u);
  EXPECT_TRUE(truth->world.walls.empty());
  ASSERT_EQ(truth->poses.size(), 2u);
  int64_t last_ns = 0;
  for (const CarmenVehicleConversion& v : c->vehicles) {
    ASSERT_TRUE(truth->poses.count(v.vehicle_id)) << v.vehicle_id;
    const std::vector<StampedPose2d>& poses = truth->poses.at(v.vehicle_id);
    ASSERT_EQ(poses.size(), v.reference.size());
    for (size_t i = 0; i < poses.size(); ++i) {
      EXPECT_EQ(poses[i].stamp_ns, v.reference[i].stamp_ns);
      EXPECT_DOUBLE_EQ(poses[i].T_world_vehicle.x_m(), v.reference[i].x_m);
      EXPECT_DOUBLE_EQ(poses[i].T_world_vehicle.y_m(), v.reference[i].y_m);
      EXPECT_NEAR(NormalizeAngle(poses[i].T_world_vehicle.yaw_rad() - v.reference[i].theta_rad), 0.0, 1e-12);
    }
    EXPECT_EQ(poses.front().stamp_ns, c->timing.scan_stamps_ns.front());  // re-timed
    last_ns = std::max(last_ns, poses.back().stamp_ns);
    EXPECT_EQ(truth->gnss.at(v.vehicle_id), false);
  }
  EXPECT_DOUBLE_EQ(truth->duration_s, NanosToSeconds(last_ns - c->timing.scan_stamps_ns.front()));

  ASSERT_EQ(truth->relative_poses.size(), 1u);
  const sim::RelativePoseTrack& r = truth->relative_poses[0];
  EXPECT_EQ(r.vehicle_a, "carmen-fleet-0");
  EXPECT_EQ(r.vehicle_b, "carmen-fleet-1");
  const std::vector<CarmenReferencePose>& a = c->vehicles[0].reference;
  const std::vector<CarmenReferencePose>& b = c->vehicles[1].reference;
  // a's stamps within b's span: all of them whose stamp is at most b's last.
  size_t within = 0;
  for (const CarmenReferencePose& p : a) within += p.stamp_ns <= b.back().stamp_ns ? 1 : 0;
  ASSERT_EQ(r.T_a_b.size(), within);
  ASSERT_GE(within, 2u);
  // At the common start both are at their first scan: T_a_b = a_0^-1 b_0 exactly.
  const Rigid2d a0({a[0].x_m, a[0].y_m}, a[0].theta_rad), b0({b[0].x_m, b[0].y_m}, b[0].theta_rad);
  EXPECT_EQ(r.T_a_b[0].stamp_ns, a[0].stamp_ns);
  const Rigid2d expected0 = a0.inverse() * b0;
  EXPECT_NEAR(r.T_a_b[0].T_world_vehicle.x_m(), expected0.x_m(), 1e-9);
  EXPECT_NEAR(r.T_a_b[0].T_world_vehicle.y_m(), expected0.y_m(), 1e-9);
  EXPECT_NEAR(r.T_a_b[0].T_world_vehicle.yaw_rad(), expected0.yaw_rad(), 1e-9);
  // Between two of b's scans, b is interpolated linearly (position) at a's stamp.
  const size_t i = 3;
  const int64_t t = a[i].stamp_ns;
  size_t j = 1;
  while (b[j].stamp_ns < t) ++j;
  const double f = static_cast<double>(t - b[j - 1].stamp_ns) / static_cast<double>(b[j].stamp_ns - b[j - 1].stamp_ns);
  const Eigen::Vector2d b_at =
      (1.0 - f) * Eigen::Vector2d(b[j - 1].x_m, b[j - 1].y_m) + f * Eigen::Vector2d(b[j].x_m, b[j].y_m);
  const double yaw_at = b[j - 1].theta_rad + f * NormalizeAngle(b[j].theta_rad - b[j - 1].theta_rad);
  const Rigid2d expected = Rigid2d({a[i].x_m, a[i].y_m}, a[i].theta_rad).inverse() * Rigid2d(b_at, yaw_at);
  EXPECT_EQ(r.T_a_b[i].stamp_ns, t);
  EXPECT_NEAR(r.T_a_b[i].T_world_vehicle.x_m(), expected.x_m(), 1e-9);
  EXPECT_NEAR(r.T_a_b[i].T_world_vehicle.y_m(), expected.y_m(), 1e-9);
  EXPECT_NEAR(r.T_a_b[i].T_world_vehicle.yaw_rad(), expected.yaw_rad(), 1e-9);
  std::filesystem::remove(path);
}

// Only the keys a CARMEN log can fill: no world, the robot's body per vehicle.
TEST(CarmenTruthTest, HoldsOnlyTheKeysOfARealLog) {
  StatusOr<CarmenConversion> c = TwoVehicles(false);
  ASSERT_TRUE(c.ok()) << c.status().message();
  const nlohmann::json j = nlohmann::json::parse(FormatCarmenTruth(*c, "carmen-fleet", 3));
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"duration_s", "relative_poses", "scenario", "seed", "vehicles"}));
  const nlohmann::json& v = j.at("vehicles").at("carmen-fleet-1");
  EXPECT_EQ(v.at("gnss"), false);
  EXPECT_DOUBLE_EQ(v.at("length_m").get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(v.at("width_m").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(v.at("center_offset_m").get<double>(), 0.0);
  // The truth does not depend on the log's frames.
  StatusOr<CarmenConversion> own = TwoVehicles(true);
  ASSERT_TRUE(own.ok());
  EXPECT_EQ(FormatCarmenTruth(*own, "carmen-fleet", 3), FormatCarmenTruth(*c, "carmen-fleet", 3));
}

}  // namespace
}  // namespace fleetslam
