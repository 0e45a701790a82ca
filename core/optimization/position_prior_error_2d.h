// The error term of an absolute position measurement of one node, e.g. a GNSS fix already converted to the
// local world frame (ENU). The antenna sits at p_node_antenna in the node frame, so the yaw is observable
// from a lever arm and the fix is not attributed to the node origin:
//
//   e = p_i + R(theta_i) * p_node_antenna - p_world_antenna_measured
//   r = S e,   S^T S = Omega (2x2 information of the fix)
//
// Use it with a robust loss (RobustLossOptions::Huber): GNSS multipath outliers are common near buildings.
// Parameter block: [x_m, y_m, yaw_rad] of node i on a Pose2Manifold.
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <cmath>

namespace fleetslam {

class PositionPriorError2d {
 public:
  PositionPriorError2d(const Eigen::Vector2d& p_world_antenna_m, const Eigen::Vector2d& p_node_antenna_m,
                       const Eigen::Matrix2d& sqrt_information)
      : p_world_antenna_m_(p_world_antenna_m),
        p_node_antenna_m_(p_node_antenna_m),
        sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* const pose_i, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose_i[2]);
    const T s = sin(pose_i[2]);
    Eigen::Matrix<T, 2, 1> e;
    e << pose_i[0] + c * p_node_antenna_m_.x() - s * p_node_antenna_m_.y() - p_world_antenna_m_.x(),
        pose_i[1] + s * p_node_antenna_m_.x() + c * p_node_antenna_m_.y() - p_world_antenna_m_.y();
    Eigen::Map<Eigen::Matrix<T, 2, 1>> r(residual);
    r = sqrt_information_.cast<T>() * e;
    return true;
  }

  // Ownership passes to the caller (normally a ceres::Problem).
  static ceres::CostFunction* Create(const Eigen::Vector2d& p_world_antenna_m, const Eigen::Vector2d& p_node_antenna_m,
                                     const Eigen::Matrix2d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<PositionPriorError2d, 2, 3>(
        new PositionPriorError2d(p_world_antenna_m, p_node_antenna_m, sqrt_information));
  }

 private:
  const Eigen::Vector2d p_world_antenna_m_;
  const Eigen::Vector2d p_node_antenna_m_;
  const Eigen::Matrix2d sqrt_information_;  // upper triangular
};

}  // namespace fleetslam
