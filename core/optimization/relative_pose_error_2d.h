// The error term of a relative SE(2) measurement between two pose graph nodes i and j: EKF relative motion,
// scan match (node to submap origin) and loop closure all use it.
//
// With poses T_world_i = (p_i, theta_i), T_world_j = (p_j, theta_j) and the measurement
// T_i_j = (p_ij, theta_ij), the error is the g2o EDGE_SE2 error Z^-1 * (T_world_i^-1 * T_world_j)
// (Kümmerle et al., "g2o", ICRA 2011, eq. 1 with the SE(2) "ominus"):
//
//   e = [ R(theta_ij)^T (R(theta_i)^T (p_j - p_i) - p_ij) ]
//       [ Wrap(theta_j - theta_i - theta_ij)              ]
//   r = S e,   S^T S = Omega (the measurement's information)
//
// so ||r||^2 is exactly the g2o chi-squared of the edge. Parameter blocks: [x_m, y_m, yaw_rad] of node i and
// of node j, each on a Pose2Manifold.
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <cmath>

#include "core/optimization/pose2_manifold.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

class RelativePoseError2d {
 public:
  RelativePoseError2d(const Rigid2d& T_i_j, const Eigen::Matrix3d& sqrt_information)
      : p_ij_m_(T_i_j.translation()),
        cos_ij_(std::cos(T_i_j.yaw_rad())),
        sin_ij_(std::sin(T_i_j.yaw_rad())),
        yaw_ij_rad_(T_i_j.yaw_rad()),
        sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* const pose_i, const T* const pose_j, T* residual) const {
    using std::cos;
    using std::sin;
    const T c_i = cos(pose_i[2]);
    const T s_i = sin(pose_i[2]);
    const T dx = pose_j[0] - pose_i[0];
    const T dy = pose_j[1] - pose_i[1];
    // u = R(theta_i)^T (p_j - p_i) - p_ij: the predicted minus the measured translation, in frame i.
    const T ux = c_i * dx + s_i * dy - p_ij_m_.x();
    const T uy = -s_i * dx + c_i * dy - p_ij_m_.y();
    Eigen::Matrix<T, 3, 1> e;
    e << cos_ij_ * ux + sin_ij_ * uy, -sin_ij_ * ux + cos_ij_ * uy, WrapAngle(pose_j[2] - pose_i[2] - yaw_ij_rad_);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * e;
    return true;
  }

  // Ownership passes to the caller (normally a ceres::Problem).
  static ceres::CostFunction* Create(const Rigid2d& T_i_j, const Eigen::Matrix3d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<RelativePoseError2d, 3, 3, 3>(
        new RelativePoseError2d(T_i_j, sqrt_information));
  }

 private:
  const Eigen::Vector2d p_ij_m_;
  const double cos_ij_;
  const double sin_ij_;
  const double yaw_ij_rad_;
  const Eigen::Matrix3d sqrt_information_;  // upper triangular
};

}  // namespace fleetslam
