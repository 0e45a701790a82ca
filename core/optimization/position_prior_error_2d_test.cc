#include "core/optimization/position_prior_error_2d.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "core/optimization/information_matrix.h"
#include "core/optimization/numeric_jacobian_test_util.h"
#include "core/transform/rigid2.h"

namespace fleetslam {
namespace {

TEST(PositionPriorError2dTest, ZeroWhenTheAntennaIsAtTheFix) {
  const Rigid2d T_world_node({10.0, -4.0}, kPi / 2);
  const Eigen::Vector2d p_node_antenna(1.5, 0.0);                         // 1.5 m ahead of the node origin
  const Eigen::Vector2d p_world_antenna = T_world_node * p_node_antenna;  // (10, -2.5)
  const double pose[3] = {T_world_node.x_m(), T_world_node.y_m(), T_world_node.yaw_rad()};
  Eigen::Vector2d r;
  PositionPriorError2d(p_world_antenna, p_node_antenna, Eigen::Matrix2d::Identity())(pose, r.data());
  EXPECT_LT(r.norm(), 1e-12);
  EXPECT_NEAR(p_world_antenna.y(), -2.5, 1e-12);
}

TEST(PositionPriorError2dTest, ResidualIsWhitened) {
  Eigen::Matrix2d information;
  information << 4.0, 0.0, 0.0, 0.25;  // sigma 0.5 m east, 2 m north
  const double pose[3] = {1.0, 2.0, 0.0};
  Eigen::Vector2d r;
  PositionPriorError2d({0.0, 0.0}, {0.0, 0.0}, SqrtInformation<2>(information))(pose, r.data());
  EXPECT_NEAR(r[0], 2.0, 1e-12);  // 1 m / 0.5 m
  EXPECT_NEAR(r[1], 1.0, 1e-12);  // 2 m / 2 m
}

TEST(PositionPriorError2dTest, AutoDiffJacobianMatchesCentralDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Eigen::Matrix2d information;
  information << 2.0, 0.3, 0.3, 0.5;
  for (int trial = 0; trial < 20; ++trial) {
    std::unique_ptr<ceres::CostFunction> cost(
        PositionPriorError2d::Create({u(rng), u(rng)}, {u(rng), u(rng)}, SqrtInformation<2>(information)));
    EXPECT_LT(testing::MaxJacobianError(*cost, {{u(rng), u(rng), u(rng)}}), 1e-6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace fleetslam
