#include "core/optimization/pose_graph_objectives.h"

#include <string>

#include "core/optimization/relative_pose_error_2d.h"
#include "core/optimization/relative_pose_error_3d.h"

namespace fleetslam {
namespace {

Status MissingNode(PoseGraphNodeId from, PoseGraphNodeId to) {
  return FailedPrecondition("edge " + std::to_string(from) + " -> " + std::to_string(to) +
                            " names a node without a pose");
}

Eigen::Matrix2d Rotation2(double yaw_rad) { return Eigen::Rotation2Dd(yaw_rad).toRotationMatrix(); }

}  // namespace

EdgePrecisions SeSyncPrecisions2d(const Eigen::Matrix3d& information, SeSyncPrecisionConvention convention) {
  EdgePrecisions p;
  if (convention == SeSyncPrecisionConvention::kInformationBlocks) {
    p.tau = 2.0 / information.topLeftCorner<2, 2>().inverse().trace();
    p.kappa = information(2, 2);
  } else {
    const Eigen::Matrix3d covariance = information.inverse();
    p.tau = 2.0 / covariance.topLeftCorner<2, 2>().trace();
    p.kappa = 1.0 / covariance(2, 2);
  }
  return p;
}

EdgePrecisions SeSyncPrecisions3d(const Eigen::Matrix<double, 6, 6>& information,
                                  SeSyncPrecisionConvention convention) {
  EdgePrecisions p;
  if (convention == SeSyncPrecisionConvention::kInformationBlocks) {
    p.tau = 3.0 / information.topLeftCorner<3, 3>().inverse().trace();
    p.kappa = 3.0 / (2.0 * information.bottomRightCorner<3, 3>().inverse().trace());
  } else {
    const Eigen::Matrix<double, 6, 6> covariance = information.inverse();
    p.tau = 3.0 / covariance.topLeftCorner<3, 3>().trace();
    p.kappa = 3.0 / (2.0 * covariance.bottomRightCorner<3, 3>().trace());
  }
  return p;
}

StatusOr<double> Chi2(const PoseGraphData& graph) {
  double chi2 = 0.0;
  if (graph.dimension == 2) {
    for (const PoseGraphEdge2d& edge : graph.edges_2d) {
      const auto from = graph.poses_2d.find(edge.from_id);
      const auto to = graph.poses_2d.find(edge.to_id);
      if (from == graph.poses_2d.end() || to == graph.poses_2d.end()) return MissingNode(edge.from_id, edge.to_id);
      const double pose_i[3] = {from->second.x_m(), from->second.y_m(), from->second.yaw_rad()};
      const double pose_j[3] = {to->second.x_m(), to->second.y_m(), to->second.yaw_rad()};
      Eigen::Vector3d e;
      RelativePoseError2d(edge.T_from_to, Eigen::Matrix3d::Identity())(pose_i, pose_j, e.data());
      chi2 += e.dot(edge.information * e);
    }
    return chi2;
  }
  for (const PoseGraphEdge3d& edge : graph.edges_3d) {
    const auto from = graph.poses_3d.find(edge.from_id);
    const auto to = graph.poses_3d.find(edge.to_id);
    if (from == graph.poses_3d.end() || to == graph.poses_3d.end()) return MissingNode(edge.from_id, edge.to_id);
    const Eigen::Quaterniond q_i = from->second.rotation.normalized();
    const Eigen::Quaterniond q_j = to->second.rotation.normalized();
    Eigen::Matrix<double, 6, 1> e;
    RelativePoseError3d(edge.T_from_to, Eigen::Matrix<double, 6, 6>::Identity())(
        from->second.translation_m.data(), q_i.coeffs().data(), to->second.translation_m.data(), q_j.coeffs().data(),
        e.data());
    chi2 += e.dot(edge.information * e);
  }
  return chi2;
}

StatusOr<double> SeSyncObjective(const PoseGraphData& graph, SeSyncPrecisionConvention convention) {
  double f = 0.0;
  if (graph.dimension == 2) {
    for (const PoseGraphEdge2d& edge : graph.edges_2d) {
      const auto from = graph.poses_2d.find(edge.from_id);
      const auto to = graph.poses_2d.find(edge.to_id);
      if (from == graph.poses_2d.end() || to == graph.poses_2d.end()) return MissingNode(edge.from_id, edge.to_id);
      const EdgePrecisions p = SeSyncPrecisions2d(edge.information, convention);
      const Eigen::Matrix2d R_i = Rotation2(from->second.yaw_rad());
      const Eigen::Matrix2d R_j = Rotation2(to->second.yaw_rad());
      const Eigen::Matrix2d R_ij = Rotation2(edge.T_from_to.yaw_rad());
      const Eigen::Vector2d dt =
          to->second.translation() - from->second.translation() - R_i * edge.T_from_to.translation();
      f += p.kappa * (R_j - R_i * R_ij).squaredNorm() + p.tau * dt.squaredNorm();
    }
    return f;
  }
  for (const PoseGraphEdge3d& edge : graph.edges_3d) {
    const auto from = graph.poses_3d.find(edge.from_id);
    const auto to = graph.poses_3d.find(edge.to_id);
    if (from == graph.poses_3d.end() || to == graph.poses_3d.end()) return MissingNode(edge.from_id, edge.to_id);
    const EdgePrecisions p = SeSyncPrecisions3d(edge.information, convention);
    const Eigen::Matrix3d R_i = from->second.rotation.normalized().toRotationMatrix();
    const Eigen::Matrix3d R_j = to->second.rotation.normalized().toRotationMatrix();
    const Eigen::Matrix3d R_ij = edge.T_from_to.rotation.normalized().toRotationMatrix();
    const Eigen::Vector3d dt =
        to->second.translation_m - from->second.translation_m - R_i * edge.T_from_to.translation_m;
    f += p.kappa * (R_j - R_i * R_ij).squaredNorm() + p.tau * dt.squaredNorm();
  }
  return f;
}

}  // namespace fleetslam
