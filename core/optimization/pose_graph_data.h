// A pose graph as it is stored in a file (g2o, TORO, iSAM) or exported by the service: initial poses and
// relative-pose measurements with their information matrices. Plain data, no solver.
//
// Conventions (those of g2o, Kümmerle et al., ICRA 2011, so that files round-trip unchanged):
// - A pose named T_world_node maps points from the node frame to the world frame.
// - An edge measures T_from_to = T_world_from^-1 * T_world_to.
// - 2D information is over the error (x_m, y_m, yaw_rad); 3D information over (x_m, y_m, z_m, qx, qy, qz),
//   the vector part of the error quaternion (about half the rotation angle, not the angle itself).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "core/transform/rigid2.h"

namespace fleetslam {

using PoseGraphNodeId = int64_t;

// The convention of the benchmark files: an edge (i, i + 1) is odometry, any other edge a loop closure.
inline bool IsOdometryEdge(PoseGraphNodeId from_id, PoseGraphNodeId to_id) {
  return from_id < std::numeric_limits<PoseGraphNodeId>::max() && to_id == from_id + 1;
}

// A rigid transform in space. T_a_b maps points from frame b to frame a: p_a = rotation * p_b + translation_m.
struct Pose3d {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion

  Pose3d inverse() const {
    const Eigen::Quaterniond r_inv = rotation.conjugate();
    return {-(r_inv * translation_m), r_inv};
  }
  Pose3d operator*(const Pose3d& rhs) const {
    return {rotation * rhs.translation_m + translation_m, (rotation * rhs.rotation).normalized()};
  }
};

struct PoseGraphEdge2d {
  PoseGraphNodeId from_id = 0;
  PoseGraphNodeId to_id = 0;
  Rigid2d T_from_to;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // over (x_m, y_m, yaw_rad)
};

struct PoseGraphEdge3d {
  PoseGraphNodeId from_id = 0;
  PoseGraphNodeId to_id = 0;
  Pose3d T_from_to;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();  // (x, y, z, qx, qy, qz)
};

// An observed 2D point landmark (iSAM LANDMARK lines): p_node_landmark measured from node `node_id`.
struct LandmarkObservation2d {
  PoseGraphNodeId node_id = 0;
  PoseGraphNodeId landmark_id = 0;
  Eigen::Vector2d p_node_landmark_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d information = Eigen::Matrix2d::Identity();
};

struct PoseGraphData {
  int dimension = 2;  // 2 or 3; a file never mixes them
  // Initial or optimised poses T_world_node. Empty after reading an edges-only file (CSAIL, iSAM files).
  std::map<PoseGraphNodeId, Rigid2d> poses_2d;
  std::map<PoseGraphNodeId, Pose3d> poses_3d;
  std::vector<PoseGraphEdge2d> edges_2d;
  std::vector<PoseGraphEdge3d> edges_3d;
  std::vector<LandmarkObservation2d> landmarks_2d;
  std::set<PoseGraphNodeId> fixed_ids;  // g2o "FIX id" lines

  std::size_t num_poses() const { return dimension == 2 ? poses_2d.size() : poses_3d.size(); }
  std::size_t num_edges() const { return dimension == 2 ? edges_2d.size() : edges_3d.size(); }
};

}  // namespace fleetslam
