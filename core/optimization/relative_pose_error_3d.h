// The error term of a relative SE(3) measurement between nodes i and j, for 3D pose graphs (g2o
// EDGE_SE3:QUAT files such as sphere2500 and parking-garage).
//
// With T_world_i = (p_i, q_i), T_world_j = (p_j, q_j) and the measurement T_i_j = (p_ij, q_ij) the error is
// g2o's EdgeSE3 error Z^-1 * (T_world_i^-1 * T_world_j) in (translation, quaternion vector) coordinates
// (Kümmerle et al., ICRA 2011; g2o types_slam3d "toVectorMQT"):
//
//   q_e = q_ij^-1 * q_i^-1 * q_j                (sign chosen so that w(q_e) >= 0)
//   e   = [ R(q_ij)^T (R(q_i)^T (p_j - p_i) - p_ij) ;  vec(q_e) ]
//   r   = S e,   S^T S = Omega
//
// vec(q_e) is about half the rotation angle; the information in g2o files is over it, so ||r||^2 is exactly
// the g2o chi-squared. Parameter blocks: p_i (3), q_i (4, Eigen order x y z w, on
// ceres::EigenQuaternionManifold), p_j (3), q_j (4).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

class RelativePoseError3d {
 public:
  RelativePoseError3d(const Pose3d& T_i_j, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : p_ij_m_(T_i_j.translation_m), q_ij_inverse_(T_i_j.rotation.conjugate()), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* const p_i_ptr, const T* const q_i_ptr, const T* const p_j_ptr, const T* const q_j_ptr,
                  T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_i(p_i_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_j(p_j_ptr);
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(q_i_ptr);
    const Eigen::Map<const Eigen::Quaternion<T>> q_j(q_j_ptr);
    const Eigen::Quaternion<T> q_i_inverse = q_i.conjugate();
    const Eigen::Quaternion<T> q_ij_inverse = q_ij_inverse_.template cast<T>();
    const Eigen::Matrix<T, 3, 1> p_ij_predicted = q_i_inverse * (p_j - p_i);
    Eigen::Quaternion<T> q_e = q_ij_inverse * (q_i_inverse * q_j);
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = q_ij_inverse * (p_ij_predicted - p_ij_m_.template cast<T>());
    e.template tail<3>() = q_e.w() < T(0.0) ? Eigen::Matrix<T, 3, 1>(-q_e.vec()) : Eigen::Matrix<T, 3, 1>(q_e.vec());
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = sqrt_information_.template cast<T>() * e;
    return true;
  }

  // Ownership passes to the caller (normally a ceres::Problem).
  static ceres::CostFunction* Create(const Pose3d& T_i_j, const Eigen::Matrix<double, 6, 6>& sqrt_information) {
    return new ceres::AutoDiffCostFunction<RelativePoseError3d, 6, 3, 4, 3, 4>(
        new RelativePoseError3d(T_i_j, sqrt_information));
  }

 private:
  const Eigen::Vector3d p_ij_m_;
  const Eigen::Quaterniond q_ij_inverse_;
  const Eigen::Matrix<double, 6, 6> sqrt_information_;  // upper triangular
};

}  // namespace fleetslam
