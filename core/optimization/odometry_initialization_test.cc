#include "core/optimization/odometry_initialization.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/optimization/test_graphs_test_util.h"

namespace fleetslam {
namespace {

TEST(OdometryInitializationTest, ChainingExactOdometryRecoversTheTrajectory) {
  const PoseGraphData truth = testing::SquareLoops2d(2);
  PoseGraphData g = truth;
  g.poses_2d.clear();
  ASSERT_TRUE(InitializeByChainingOdometry(&g).ok());
  ASSERT_EQ(g.poses_2d.size(), truth.poses_2d.size());
  for (const auto& [id, T] : truth.poses_2d) {
    EXPECT_NEAR((g.poses_2d.at(id).translation() - T.translation()).norm(), 0.0, 1e-9) << id;
  }
}

TEST(OdometryInitializationTest, ReversedEdgesAndGapsAreBridged) {
  PoseGraphData g = testing::SquareLoops2d(2);
  const PoseGraphData truth = g;
  g.poses_2d.clear();
  // Reverse odometry edge 3 -> 4 and drop odometry 20 -> 21 (a loop closure 5 -> 21 still reaches 21).
  for (PoseGraphEdge2d& e : g.edges_2d) {
    if (e.from_id == 3 && e.to_id == 4) e = {4, 3, e.T_from_to.inverse(), e.information};
  }
  g.edges_2d.erase(std::remove_if(g.edges_2d.begin(), g.edges_2d.end(),
                                  [](const PoseGraphEdge2d& e) { return e.from_id == 20 && e.to_id == 21; }),
                   g.edges_2d.end());
  ASSERT_TRUE(InitializeByChainingOdometry(&g).ok());
  EXPECT_NEAR((g.poses_2d.at(21).translation() - truth.poses_2d.at(21).translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((g.poses_2d.at(4).translation() - truth.poses_2d.at(4).translation()).norm(), 0.0, 1e-9);
}

TEST(OdometryInitializationTest, DisconnectedGraphIsRejected) {
  PoseGraphData g;
  g.edges_2d.push_back({0, 1, Rigid2d({1.0, 0.0}, 0.0), Eigen::Matrix3d::Identity()});
  g.edges_2d.push_back({5, 6, Rigid2d({1.0, 0.0}, 0.0), Eigen::Matrix3d::Identity()});
  const Status status = InitializeByChainingOdometry(&g);
  EXPECT_EQ(status.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(status.message().find("not connected"), std::string::npos);
}

TEST(OdometryInitializationTest, Works3d) {
  const PoseGraphData truth = testing::Helix3d(30);
  PoseGraphData g = truth;
  g.poses_3d = {{0, truth.poses_3d.at(0)}};  // only the root's pose: it is kept, the rest is computed
  ASSERT_TRUE(InitializeByChainingOdometry(&g).ok());
  EXPECT_NEAR((g.poses_3d.at(29).translation_m - truth.poses_3d.at(29).translation_m).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam
