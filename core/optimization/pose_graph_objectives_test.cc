#include "core/optimization/pose_graph_objectives.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fleetslam {
namespace {

// Two nodes, one edge, errors known by hand.
PoseGraphData TwoNodes2d(const Eigen::Matrix3d& information) {
  PoseGraphData g;
  g.poses_2d[0] = Rigid2d({0.0, 0.0}, 0.0);
  g.poses_2d[1] = Rigid2d({1.1, 0.0}, 0.1);  // measured (1, 0, 0): translation error 0.1 m, rotation 0.1 rad
  g.edges_2d.push_back({0, 1, Rigid2d({1.0, 0.0}, 0.0), information});
  return g;
}

TEST(PoseGraphObjectivesTest, Chi2AndSeSyncOf2dEdge) {
  const Eigen::Matrix3d information = Eigen::Vector3d(100.0, 100.0, 400.0).asDiagonal();
  const PoseGraphData g = TwoNodes2d(information);
  // chi2 = 100 * 0.1^2 + 400 * 0.1^2
  EXPECT_NEAR(Chi2(g).value(), 5.0, 1e-12);
  // tau = 2 / tr(diag(0.01, 0.01)) = 100, kappa = 400; ||R(0.1) - I||_F^2 = 4 (1 - cos 0.1).
  EXPECT_NEAR(SeSyncObjective(g).value(), 400.0 * 4.0 * (1.0 - std::cos(0.1)) + 100.0 * 0.01, 1e-12);
}

TEST(PoseGraphObjectivesTest, PrecisionConventionsDifferOnlyWithCoupling) {
  Eigen::Matrix3d information = Eigen::Vector3d(50.0, 200.0, 1000.0).asDiagonal();
  const EdgePrecisions a = SeSyncPrecisions2d(information, SeSyncPrecisionConvention::kInformationBlocks);
  const EdgePrecisions b = SeSyncPrecisions2d(information, SeSyncPrecisionConvention::kCovarianceBlocks);
  EXPECT_NEAR(a.tau, 2.0 / (1.0 / 50.0 + 1.0 / 200.0), 1e-12);
  EXPECT_NEAR(a.tau, b.tau, 1e-9);
  EXPECT_NEAR(a.kappa, b.kappa, 1e-9);
  information(1, 2) = information(2, 1) = 185.0;  // intel.g2o couples y and yaw
  const EdgePrecisions c = SeSyncPrecisions2d(information, SeSyncPrecisionConvention::kCovarianceBlocks);
  EXPECT_GT(std::abs(c.kappa - a.kappa), 1.0);
}

TEST(PoseGraphObjectivesTest, SeSync3dUsesKappaFromRotationCovariance) {
  PoseGraphData g;
  g.dimension = 3;
  g.poses_3d[0] = Pose3d();
  g.poses_3d[1] = Pose3d{{1.0, 0.0, 0.0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))};
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
  information.diagonal() << 10, 10, 10, 400, 400, 400;
  g.edges_3d.push_back({0, 1, Pose3d{{1.0, 0.0, 0.0}, Eigen::Quaterniond::Identity()}, information});
  // kappa = 3 / (2 * 3 / 400) = 200; ||R - I||_F^2 = 4 (1 - cos 0.2); no translation error.
  EXPECT_NEAR(SeSyncObjective(g).value(), 200.0 * 4.0 * (1.0 - std::cos(0.2)), 1e-9);
  // chi2 over the quaternion vector: 400 sin^2(0.1).
  EXPECT_NEAR(Chi2(g).value(), 400.0 * std::pow(std::sin(0.1), 2), 1e-9);
}

TEST(PoseGraphObjectivesTest, MissingPoseIsAnError) {
  PoseGraphData g = TwoNodes2d(Eigen::Matrix3d::Identity());
  g.poses_2d.erase(1);
  EXPECT_EQ(Chi2(g).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(SeSyncObjective(g).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace fleetslam
