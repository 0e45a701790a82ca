// A pose graph of SE(3) nodes with relative-pose factors (RelativePoseError3d): the 3D benchmark graphs
// and, later, vehicles whose pitch and roll matter. Positions are Euclidean parameter blocks, orientations
// unit quaternions on ceres::EigenQuaternionManifold. Solved as described in pose_graph_solver_options.h.
//
// Not thread-safe: one owner calls everything.
#pragma once

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <map>
#include <memory>
#include <vector>

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"
#include "core/optimization/pose_graph_solver_options.h"
#include "core/optimization/robust_loss.h"

namespace fleetslam {

class PoseGraph3d {
 public:
  // INVALID_ARGUMENT when the options are not valid.
  static StatusOr<std::unique_ptr<PoseGraph3d>> Create(const PoseGraphSolverOptions& options);
  PoseGraph3d(const PoseGraph3d&) = delete;
  PoseGraph3d& operator=(const PoseGraph3d&) = delete;

  // ALREADY_EXISTS for a known id, INVALID_ARGUMENT for a non-finite pose or a zero quaternion.
  Status AddNode(PoseGraphNodeId id, const Pose3d& T_world_node);
  // Information over (x, y, z, qx, qy, qz) of the error quaternion's vector part, as in g2o files.
  Status AddRelativePose(PoseGraphNodeId from_id, PoseGraphNodeId to_id, const Pose3d& T_from_to,
                         const Eigen::Matrix<double, 6, 6>& information,
                         const RobustLossOptions& loss = RobustLossOptions::None());
  Status SetNodeConstant(PoseGraphNodeId id, bool constant);

  StatusOr<PoseGraphSolveReport> OptimizeIncremental();
  StatusOr<PoseGraphSolveReport> OptimizeFull();

  StatusOr<Pose3d> Pose(PoseGraphNodeId id) const;
  std::map<PoseGraphNodeId, Pose3d> Poses() const;
  PoseGraphData ToPoseGraphData() const;

  std::size_t num_nodes() const { return nodes_.size(); }
  std::size_t num_relative_poses() const { return edges_.size(); }

 private:
  struct Node {
    double position[3] = {0.0, 0.0, 0.0};       // translation of T_world_node, m
    double rotation[4] = {0.0, 0.0, 0.0, 1.0};  // x, y, z, w (Eigen's storage order)
    bool user_constant = false;
  };

  explicit PoseGraph3d(const PoseGraphSolverOptions& options);
  StatusOr<PoseGraphSolveReport> Solve(int max_iterations, int window_nodes);

  const PoseGraphSolverOptions options_;
  ceres::EigenQuaternionManifold quaternion_manifold_;  // shared; the problem does not own it
  std::unique_ptr<ceres::Problem> problem_;
  std::map<PoseGraphNodeId, Node> nodes_;
  std::vector<PoseGraphNodeId> insertion_order_;
  std::vector<PoseGraphEdge3d> edges_;
};

}  // namespace fleetslam
