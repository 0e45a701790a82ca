#include "core/engine/local_slam.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// Walls of a 40 m x 30 m room, seen from the vehicle at T_room_vehicle: rays from the vehicle origin to
// wall points within 25 m.
std::vector<Ray> SeeRoom(const Rigid2d& T_room_vehicle, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<Eigen::Vector2d> walls;
  for (double x = -20.0; x <= 20.0; x += 0.5) {
    walls.push_back({x, -15.0});
    walls.push_back({x, 15.0});
  }
  for (double y = -15.0; y <= 15.0; y += 0.5) {
    walls.push_back({-20.0, y});
    walls.push_back({20.0, y});
  }
  for (double y = -3.0; y <= 3.0; y += 0.5) walls.push_back({5.0, y});  // a pillar row breaks the symmetry
  const Rigid2d T_vehicle_room = T_room_vehicle.inverse();
  std::vector<Ray> rays;
  for (const auto& p : walls) {
    const Eigen::Vector2d q = T_vehicle_room * p;
    if (q.norm() > 25.0) continue;
    Ray r;
    r.origin_m = Eigen::Vector2d::Zero();
    r.hit_m = q + Eigen::Vector2d(noise(*rng), noise(*rng));
    r.range_sigma_m = 0.1;
    rays.push_back(r);
  }
  return rays;
}

TEST(LocalSlamTest, CorrectsAnOdometryThatDrifts) {
  std::mt19937 rng(4);
  LocalSlamOptions options;
  options.cycles_per_scan = 2;
  auto slam = LocalSlam::Create(options, RayInsertionOptions{});
  ASSERT_TRUE(slam.ok()) << slam.status().ToString();
  // The vehicle creeps along x; the odometry overestimates the distance by 10 % and turns by 0.2 deg per step.
  Rigid2d T_odom_vehicle;
  std::vector<LocalSlamNode> nodes;
  for (int k = 0; k < 60; ++k) {
    const Rigid2d truth({-10.0 + 0.25 * k, 0.0}, 0.0);
    if (k > 0) T_odom_vehicle = T_odom_vehicle * Rigid2d({0.275, 0.0}, 0.0035);
    if (auto node = (*slam)->AddCycle(int64_t{100000000} * k, T_odom_vehicle, SeeRoom(truth, &rng))) {
      nodes.push_back(std::move(*node));
    }
  }
  const Rigid2d truth_last({-10.0 + 0.25 * 59, 0.0}, 0.0);
  // The odometry alone ends 1.5 m and 12 deg off; the corrected pose, in the frame of the first pose (which
  // is the truth's at k = 0 shifted by (-10, 0)), must be close to the truth.
  const Rigid2d corrected = (*slam)->T_local_odom() * T_odom_vehicle;
  const Rigid2d truth_in_first = Rigid2d({-10.0, 0.0}, 0.0).inverse() * truth_last;
  EXPECT_GT((T_odom_vehicle.translation() - truth_in_first.translation()).norm(), 1.0);
  EXPECT_LT((corrected.translation() - truth_in_first.translation()).norm(), 0.3);
  EXPECT_LT(std::abs(NormalizeAngle(corrected.yaw_rad() - truth_in_first.yaw_rad())), 0.02);
  EXPECT_GT((*slam)->counters().matched, 20u);
  // One node per scan of two cycles, each inserted into one or two submaps; matched nodes carry the match's
  // covariance for the submap they were matched against, and the relative poses agree with the local poses.
  ASSERT_EQ(nodes.size(), 30u);
  std::map<int, Rigid2d> T_local_submap;
  int with_covariance = 0;
  for (const LocalSlamNode& n : nodes) {
    EXPECT_EQ(n.stamp_ns, int64_t{100000000} * (2 * n.index + 1));
    for (const auto& s : n.started) T_local_submap[s->index()] = s->T_local_submap();
    ASSERT_GE(n.insertions.size(), 1u);
    ASSERT_LE(n.insertions.size(), 2u);
    for (const auto& i : n.insertions) {
      ASSERT_TRUE(T_local_submap.count(i.submap_index));
      const Rigid2d recomposed = T_local_submap[i.submap_index] * i.T_submap_node;
      EXPECT_LT((recomposed.translation() - n.T_local_node.translation()).norm(), 1e-9);
      if (i.covariance) {
        ++with_covariance;
        EXPECT_GT(i.covariance->determinant(), 0.0);
      }
    }
    EXPECT_FALSE(n.rays_node->empty());
  }
  EXPECT_EQ(with_covariance, static_cast<int>((*slam)->counters().matched));
}

TEST(LocalSlamTest, TooFewPointsKeepTheCorrectionAndBadOptionsNameTheField) {
  auto slam = LocalSlam::Create(LocalSlamOptions{}, RayInsertionOptions{});
  ASSERT_TRUE(slam.ok());
  for (int k = 0; k < 10; ++k) (*slam)->AddCycle(k, Rigid2d({0.1 * k, 0.0}, 0.0), {});
  EXPECT_EQ((*slam)->counters().too_few_points, 2u);
  EXPECT_EQ((*slam)->T_local_odom().translation(), Eigen::Vector2d::Zero());
  LocalSlamOptions bad;
  bad.cycles_per_scan = 0;
  const auto b = LocalSlam::Create(bad, RayInsertionOptions{});
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("cycles_per_scan"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
