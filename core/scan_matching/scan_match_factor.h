// From a matcher's covariance of T_grid_scan to the information of the pose-graph factor that carries it
// (RelativePoseError2d, core/optimization/relative_pose_error_2d.h).
//
// The factor relates node i (whose pose is the grid's frame origin, e.g. a submap) and the scan's node j with
// T_i_j = T_grid_i^-1 * T_grid_scan. If the matched pose has noise [n_p, n_yaw] in the grid frame, the
// factor's error at the true poses is e = -[R(yaw_j)^T n_p, n_yaw] (R(theta_i + theta_ij) = R(yaw_j)), so
//   Cov(e) = B Sigma_grid B^T,   B = blockdiag(R(yaw_grid_scan)^T, 1),
// whatever T_grid_i is. The information is its inverse.
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/common/status.h"
#include "core/optimization/information_matrix.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

inline Eigen::Matrix3d ScanMatchErrorCovariance(const Rigid2d& T_grid_scan, const Eigen::Matrix3d& covariance_grid) {
  Eigen::Matrix3d B = Eigen::Matrix3d::Identity();
  B.topLeftCorner<2, 2>() = T_grid_scan.rotation().transpose();
  const Eigen::Matrix3d covariance = B * covariance_grid * B.transpose();
  return 0.5 * (covariance + covariance.transpose());
}

// The information matrix for RelativePoseError2d; INVALID_ARGUMENT naming `what` when the covariance is not
// symmetric positive definite.
inline StatusOr<Eigen::Matrix3d> ScanMatchFactorInformation(const Rigid2d& T_grid_scan,
                                                            const Eigen::Matrix3d& covariance_grid,
                                                            const std::string& what) {
  return InformationFromCovariance<3>(ScanMatchErrorCovariance(T_grid_scan, covariance_grid), what);
}

}  // namespace fleetslam
