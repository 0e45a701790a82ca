#include "core/optimization/chordal_initialization.h"

#include <gtest/gtest.h>

#include "core/optimization/odometry_initialization.h"
#include "core/optimization/test_graphs_test_util.h"
#include "core/optimization/trajectory_error.h"

namespace fleetslam {
namespace {

TEST(ChordalInitializationTest, ExactMeasurementsGiveTheExactTrajectory2d) {
  const PoseGraphData truth = testing::SquareLoops2d(3);
  PoseGraphData g = truth;
  g.poses_2d.clear();
  ASSERT_TRUE(InitializeChordal(&g).ok());
  for (const auto& [id, T] : truth.poses_2d) {
    EXPECT_NEAR((g.poses_2d.at(id).translation() - T.translation()).norm(), 0.0, 1e-9) << id;
    EXPECT_NEAR(NormalizeAngle(g.poses_2d.at(id).yaw_rad() - T.yaw_rad()), 0.0, 1e-9) << id;
  }
}

TEST(ChordalInitializationTest, ExactMeasurementsGiveTheExactTrajectory3d) {
  const PoseGraphData truth = testing::Helix3d(40);
  PoseGraphData g = truth;
  g.poses_3d = {{0, truth.poses_3d.at(0)}};  // only the root's pose: it is kept, the rest is computed
  ASSERT_TRUE(InitializeChordal(&g).ok());
  for (const auto& [id, T] : truth.poses_3d) {
    EXPECT_NEAR((g.poses_3d.at(id).translation_m - T.translation_m).norm(), 0.0, 1e-8) << id;
    EXPECT_NEAR(g.poses_3d.at(id).rotation.angularDistance(T.rotation), 0.0, 1e-8) << id;
  }
}

TEST(ChordalInitializationTest, RotationNoiseHurtsOdometryChainingMoreThanChordal) {
  // Large rotation noise: the odometry chain drifts, the loop closures pull chordal back.
  const PoseGraphData truth = testing::SquareLoops2d(4);
  PoseGraphData noisy = testing::SquareLoops2d(4, 0.02, 0.15, 42);
  noisy.poses_2d.clear();
  PoseGraphData chained = noisy;
  PoseGraphData chordal = noisy;
  ASSERT_TRUE(InitializeByChainingOdometry(&chained).ok());
  ASSERT_TRUE(InitializeChordal(&chordal).ok());
  const double ate_chained = ComputeAte(chained.poses_2d, truth.poses_2d).value().rmse_m;
  const double ate_chordal = ComputeAte(chordal.poses_2d, truth.poses_2d).value().rmse_m;
  EXPECT_LT(ate_chordal, 0.5 * ate_chained) << ate_chordal << " vs " << ate_chained;
}

TEST(ChordalInitializationTest, DisconnectedGraphIsRejected) {
  PoseGraphData g;
  g.edges_2d.push_back({0, 1, Rigid2d({1.0, 0.0}, 0.0), Eigen::Matrix3d::Identity()});
  g.edges_2d.push_back({2, 3, Rigid2d({1.0, 0.0}, 0.0), Eigen::Matrix3d::Identity()});
  EXPECT_EQ(InitializeChordal(&g).code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace fleetslam
