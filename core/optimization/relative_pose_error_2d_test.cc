#include "core/optimization/relative_pose_error_2d.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "core/optimization/information_matrix.h"
#include "core/optimization/numeric_jacobian_test_util.h"

namespace fleetslam {
namespace {

Eigen::Matrix3d TestInformation() {
  Eigen::Matrix3d information;
  information << 115.2, -9.9, -7.1, -9.9, 347.4, 185.4, -7.1, 185.4, 224.6;  // coupled, like intel.g2o
  return information;
}

TEST(RelativePoseError2dTest, ZeroAtConsistentPoses) {
  const Rigid2d T_w_i({1.0, 2.0}, 0.7);
  const Rigid2d T_i_j({0.5, -0.3}, 2.9);
  const Rigid2d T_w_j = T_w_i * T_i_j;
  const double pose_i[3] = {T_w_i.x_m(), T_w_i.y_m(), T_w_i.yaw_rad()};
  const double pose_j[3] = {T_w_j.x_m(), T_w_j.y_m(), T_w_j.yaw_rad()};  // yaw wrapped past pi
  Eigen::Vector3d r;
  RelativePoseError2d(T_i_j, SqrtInformation<3>(TestInformation()))(pose_i, pose_j, r.data());
  EXPECT_LT(r.norm(), 1e-12);
}

TEST(RelativePoseError2dTest, SquaredResidualIsTheG2oChi2) {
  const Rigid2d T_i_j({1.0, 0.2}, 0.3);
  const double pose_i[3] = {0.0, 0.0, 0.1};
  const double pose_j[3] = {1.1, 0.5, 0.35};
  Eigen::Vector3d e, r;
  RelativePoseError2d(T_i_j, Eigen::Matrix3d::Identity())(pose_i, pose_j, e.data());
  RelativePoseError2d(T_i_j, SqrtInformation<3>(TestInformation()))(pose_i, pose_j, r.data());
  EXPECT_NEAR(r.squaredNorm(), e.dot(TestInformation() * e), 1e-9);
  // e = Z^-1 (T_i^-1 T_j) by hand.
  const Rigid2d expected = T_i_j.inverse() * (Rigid2d({0.0, 0.0}, 0.1).inverse() * Rigid2d({1.1, 0.5}, 0.35));
  EXPECT_NEAR(e[0], expected.x_m(), 1e-12);
  EXPECT_NEAR(e[1], expected.y_m(), 1e-12);
  EXPECT_NEAR(e[2], expected.yaw_rad(), 1e-12);
}

TEST(RelativePoseError2dTest, AngleErrorTakesTheShortWayRound) {
  const Rigid2d T_i_j({0.0, 0.0}, kPi - 0.05);
  const double pose_i[3] = {0.0, 0.0, 0.0};
  const double pose_j[3] = {0.0, 0.0, -kPi + 0.05};
  Eigen::Vector3d e;
  RelativePoseError2d(T_i_j, Eigen::Matrix3d::Identity())(pose_i, pose_j, e.data());
  EXPECT_NEAR(e[2], 0.1, 1e-12);
}

TEST(RelativePoseError2dTest, AutoDiffJacobianMatchesCentralDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid2d T_i_j({u(rng), u(rng)}, u(rng));
    std::unique_ptr<ceres::CostFunction> cost(
        RelativePoseError2d::Create(T_i_j, SqrtInformation<3>(TestInformation())));
    // Keep the angle error away from the wrap discontinuity at +-pi, where no derivative exists.
    const double yaw_i = u(rng);
    const double yaw_j = yaw_i + T_i_j.yaw_rad() + 0.3 * u(rng) / 3.0;
    EXPECT_LT(testing::MaxJacobianError(*cost, {{u(rng), u(rng), yaw_i}, {u(rng), u(rng), yaw_j}}), 1e-6)
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace fleetslam
