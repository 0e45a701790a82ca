// The planar pose graph of the SLAM back end: nodes are SE(2) poses T_world_node of trajectory nodes and
// submap origins; factors are relative poses (EKF relative motion, scan match node-to-submap, loop closure;
// RelativePoseError2d) and absolute position priors (GNSS; PositionPriorError2d), each with its own robust
// loss. Solved with Ceres as described in pose_graph_solver_options.h.
//
// Not thread-safe: one owner (the trajectory's optimisation thread) calls everything.
#pragma once

#include <ceres/problem.h>

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/status.h"
#include "core/optimization/pose2_manifold.h"
#include "core/optimization/pose_graph_data.h"
#include "core/optimization/pose_graph_solver_options.h"
#include "core/optimization/robust_loss.h"
#include "core/transform/rigid2.h"

namespace ceres {
class LossFunctionWrapper;
}  // namespace ceres

namespace fleetslam {

enum class PoseGraphNodeKind { kTrajectoryNode, kSubmapOrigin };
enum class RelativePoseKind { kOdometry, kScanMatch, kLoopClosure };

class PoseGraph2d {
 public:
  // INVALID_ARGUMENT (from Create) when the options are not valid.
  static StatusOr<std::unique_ptr<PoseGraph2d>> Create(const PoseGraphSolverOptions& options);
  PoseGraph2d(const PoseGraph2d&) = delete;
  PoseGraph2d& operator=(const PoseGraph2d&) = delete;

  // ALREADY_EXISTS for a known id, INVALID_ARGUMENT for a non-finite pose.
  Status AddNode(PoseGraphNodeId id, const Rigid2d& T_world_node,
                 PoseGraphNodeKind kind = PoseGraphNodeKind::kTrajectoryNode);
  // Measurement T_from_to with its information over (x_m, y_m, yaw_rad) in the frame of `from`, e.g. the
  // inverse of the EKF's relative-motion covariance (InformationFromCovariance). NOT_FOUND for unknown nodes.
  Status AddRelativePose(RelativePoseKind kind, PoseGraphNodeId from_id, PoseGraphNodeId to_id,
                         const Rigid2d& T_from_to, const Eigen::Matrix3d& information,
                         const RobustLossOptions& loss = RobustLossOptions::None());
  // A fix p_world_antenna (local world frame, m) of the antenna mounted at p_node_antenna in the node frame.
  Status AddPositionPrior(PoseGraphNodeId id, const Eigen::Vector2d& p_world_antenna_m,
                          const Eigen::Matrix2d& information,
                          const Eigen::Vector2d& p_node_antenna_m = Eigen::Vector2d::Zero(),
                          const RobustLossOptions& loss = RobustLossOptions::Huber(3.0));
  // Holds a node at its current pose (e.g. a frozen trajectory) or releases it.
  Status SetNodeConstant(PoseGraphNodeId id, bool constant);
  // Moves a node (e.g. a constant one whose owner re-solved it elsewhere); the next solve starts there.
  // NOT_FOUND for an unknown node, INVALID_ARGUMENT for a non-finite pose.
  Status SetNodePose(PoseGraphNodeId id, const Rigid2d& T_world_node);

  // Every relative-pose factor of `kind`, present and future, uses `loss` instead of the loss it was added
  // with; nullopt restores each factor's own. For loss schedules (a convex start, then a redescending loss).
  // INVALID_ARGUMENT for an invalid loss.
  Status OverrideLoss(RelativePoseKind kind, const std::optional<RobustLossOptions>& loss);

  // Each relative-pose factor of `kind` at the current poses: its whitened squared residual (chi2, before any
  // loss) and the weight the loss in force gives it (RobustLossWeight).
  struct FactorResidual {
    PoseGraphNodeId from_id = 0;
    PoseGraphNodeId to_id = 0;
    double chi2 = 0.0;
    double weight = 1.0;
  };
  std::vector<FactorResidual> Residuals(RelativePoseKind kind) const;

  StatusOr<PoseGraphSolveReport> OptimizeIncremental();
  StatusOr<PoseGraphSolveReport> OptimizeFull();

  StatusOr<Rigid2d> Pose(PoseGraphNodeId id) const;
  std::map<PoseGraphNodeId, Rigid2d> Poses() const;
  // Nodes and relative-pose factors as g2o data (for export); position priors are not included.
  PoseGraphData ToPoseGraphData() const;

  std::size_t num_nodes() const { return nodes_.size(); }
  std::size_t num_relative_poses() const { return edges_.size(); }
  std::size_t num_position_priors() const { return num_position_priors_; }

 private:
  struct Node {
    double pose[3] = {0.0, 0.0, 0.0};  // x_m, y_m, yaw_rad of T_world_node; the Ceres parameter block
    PoseGraphNodeKind kind = PoseGraphNodeKind::kTrajectoryNode;
    bool user_constant = false;
  };

  explicit PoseGraph2d(const PoseGraphSolverOptions& options);
  StatusOr<PoseGraphSolveReport> Solve(int max_iterations, int window_nodes);

  // Per relative-pose factor, parallel to edges_.
  struct Factor {
    RelativePoseKind kind = RelativePoseKind::kOdometry;
    RobustLossOptions own_loss;
    ceres::LossFunctionWrapper* loss = nullptr;  // owned by problem_
    ceres::ResidualBlockId residual_block = nullptr;
  };
  const RobustLossOptions& LossInForce(const Factor& factor) const;

  const PoseGraphSolverOptions options_;
  Pose2Manifold manifold_;  // shared by all parameter blocks; the problem does not own it
  std::unique_ptr<ceres::Problem> problem_;
  std::map<PoseGraphNodeId, Node> nodes_;  // std::map: parameter block addresses stay valid
  std::vector<PoseGraphNodeId> insertion_order_;
  std::vector<PoseGraphEdge2d> edges_;
  std::vector<Factor> factors_;
  std::map<RelativePoseKind, RobustLossOptions> loss_overrides_;
  std::map<PoseGraphNodeId, int> position_prior_count_;
  std::size_t num_position_priors_ = 0;
};

}  // namespace fleetslam
