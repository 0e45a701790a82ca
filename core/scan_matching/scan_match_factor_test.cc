#include "core/scan_matching/scan_match_factor.h"

#include <gtest/gtest.h>

#include <random>

#include "core/optimization/relative_pose_error_2d.h"

namespace fleetslam {
namespace {

// Perturbs the matched pose with noise of a known grid-frame covariance and checks the covariance of
// RelativePoseError2d's error at the true poses against ScanMatchErrorCovariance (Monte Carlo).
TEST(ScanMatchFactorTest, ErrorCovarianceMatchesMonteCarloOfTheFactorError) {
  Eigen::Matrix3d covariance_grid;
  covariance_grid << 0.04, 0.01, 0.002, 0.01, 0.01, -0.001, 0.002, -0.001, 0.0009;
  const Rigid2d T_grid_i({5.0, -2.0}, 0.8);    // e.g. the submap's origin node
  const Rigid2d T_grid_scan({9.0, 3.0}, 2.2);  // the true scan pose
  const Eigen::Matrix3d L = covariance_grid.llt().matrixL();
  std::mt19937 rng(71);
  std::normal_distribution<double> n(0.0, 1.0);
  const double pose_i[3] = {T_grid_i.x_m(), T_grid_i.y_m(), T_grid_i.yaw_rad()};
  const double pose_j[3] = {T_grid_scan.x_m(), T_grid_scan.y_m(), T_grid_scan.yaw_rad()};
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  const int kSamples = 40000;
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Vector3d noise = L * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Rigid2d measured(T_grid_scan.translation() + noise.head<2>(), T_grid_scan.yaw_rad() + noise[2]);
    Eigen::Vector3d e;
    RelativePoseError2d(T_grid_i.inverse() * measured, Eigen::Matrix3d::Identity())(pose_i, pose_j, e.data());
    empirical += e * e.transpose() / kSamples;
  }
  const Eigen::Matrix3d predicted = ScanMatchErrorCovariance(T_grid_scan, covariance_grid);
  EXPECT_LT((empirical - predicted).cwiseAbs().maxCoeff(), 0.03 * predicted.cwiseAbs().maxCoeff())
      << "empirical\n" << empirical << "\npredicted\n" << predicted;
  const auto information = ScanMatchFactorInformation(T_grid_scan, covariance_grid, "scan match 3 -> 7");
  ASSERT_TRUE(information.ok());
  EXPECT_TRUE((*information * predicted).isIdentity(1e-6));
}

TEST(ScanMatchFactorTest, RejectsANonPositiveDefiniteCovariance) {
  const auto information = ScanMatchFactorInformation(Rigid2d(), Eigen::Matrix3d::Zero(), "scan match 3 -> 7");
  EXPECT_EQ(information.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(information.status().message().find("scan match 3 -> 7"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
