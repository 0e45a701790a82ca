#include "core/optimization/pose_graph_3d.h"

#include <gtest/gtest.h>

#include "core/optimization/test_graphs_test_util.h"

namespace fleetslam {
namespace {

TEST(PoseGraph3dTest, RecoversAKnownTrajectoryFromAPerturbedStart) {
  const PoseGraphData truth = testing::Helix3d(36);
  StatusOr<std::unique_ptr<PoseGraph3d>> graph = PoseGraph3d::Create({});
  ASSERT_TRUE(graph.ok());
  for (const auto& [id, T] : truth.poses_3d) {
    const double s = id == 0 ? 0.0 : 0.3;
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(s, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()));
    ASSERT_TRUE((*graph)->AddNode(id, Pose3d{T.translation_m + Eigen::Vector3d(s, -s, s), T.rotation * tilt}).ok());
  }
  for (const PoseGraphEdge3d& e : truth.edges_3d) {
    ASSERT_TRUE((*graph)->AddRelativePose(e.from_id, e.to_id, e.T_from_to, e.information).ok());
  }
  const StatusOr<PoseGraphSolveReport> report = (*graph)->OptimizeFull();
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_LT(report->final_cost, 1e-14) << report->summary;
  for (const auto& [id, T] : truth.poses_3d) {
    const Pose3d estimate = (*graph)->Pose(id).value();
    EXPECT_NEAR((estimate.translation_m - T.translation_m).norm(), 0.0, 1e-6) << id;
    EXPECT_NEAR(estimate.rotation.angularDistance(T.rotation), 0.0, 1e-6) << id;
  }
}

TEST(PoseGraph3dTest, RejectsBadInput) {
  StatusOr<std::unique_ptr<PoseGraph3d>> graph = PoseGraph3d::Create({});
  ASSERT_TRUE(graph.ok());
  PoseGraph3d& g = **graph;
  EXPECT_EQ(g.AddNode(0, Pose3d{{0, 0, 0}, Eigen::Quaterniond(0, 0, 0, 0)}).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(g.AddNode(0, Pose3d()).ok());
  ASSERT_TRUE(g.AddNode(1, Pose3d()).ok());
  EXPECT_EQ(g.AddNode(1, Pose3d()).code(), StatusCode::kAlreadyExists);
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_EQ(g.AddRelativePose(0, 7, Pose3d(), information).code(), StatusCode::kNotFound);
  information(4, 4) = 0.0;
  EXPECT_EQ(g.AddRelativePose(0, 1, Pose3d(), information).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(g.num_relative_poses(), 0u);
}

}  // namespace
}  // namespace fleetslam
