#include "core/optimization/pose_graph_3d.h"

#include <ceres/loss_function.h>
#include <ceres/solver.h>

#include <string>

#include "core/optimization/information_matrix.h"
#include "core/optimization/relative_pose_error_3d.h"

namespace fleetslam {
namespace {

ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one manifold owned by PoseGraph3d
  return options;
}

Pose3d NodePose(const double* position, const double* rotation) {
  return {Eigen::Vector3d(position[0], position[1], position[2]),
          Eigen::Quaterniond(rotation[3], rotation[0], rotation[1], rotation[2]).normalized()};
}

}  // namespace

StatusOr<std::unique_ptr<PoseGraph3d>> PoseGraph3d::Create(const PoseGraphSolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("pose graph options: " + error);
  return std::unique_ptr<PoseGraph3d>(new PoseGraph3d(options));
}

PoseGraph3d::PoseGraph3d(const PoseGraphSolverOptions& options)
    : options_(options), problem_(std::make_unique<ceres::Problem>(ProblemOptions())) {}

Status PoseGraph3d::AddNode(PoseGraphNodeId id, const Pose3d& T_world_node) {
  if (nodes_.count(id) > 0) return AlreadyExists("pose graph node " + std::to_string(id) + " already exists");
  if (!T_world_node.translation_m.allFinite() || !T_world_node.rotation.coeffs().allFinite() ||
      T_world_node.rotation.norm() < 1e-9) {
    return InvalidArgument("pose graph node " + std::to_string(id) + ": pose is not finite or has a zero quaternion");
  }
  Node& node = nodes_[id];
  Eigen::Map<Eigen::Vector3d>(node.position) = T_world_node.translation_m;
  Eigen::Map<Eigen::Vector4d>(node.rotation) = T_world_node.rotation.normalized().coeffs();
  problem_->AddParameterBlock(node.position, 3);
  problem_->AddParameterBlock(node.rotation, 4, &quaternion_manifold_);
  insertion_order_.push_back(id);
  return Status::Ok();
}

Status PoseGraph3d::AddRelativePose(PoseGraphNodeId from_id, PoseGraphNodeId to_id, const Pose3d& T_from_to,
                                    const Eigen::Matrix<double, 6, 6>& information, const RobustLossOptions& loss) {
  const std::string what = "relative pose " + std::to_string(from_id) + " -> " + std::to_string(to_id);
  const auto from = nodes_.find(from_id);
  const auto to = nodes_.find(to_id);
  if (from == nodes_.end() || to == nodes_.end()) return NotFound(what + ": unknown node");
  if (from_id == to_id) return InvalidArgument(what + ": a node cannot be related to itself");
  if (!T_from_to.translation_m.allFinite() || !T_from_to.rotation.coeffs().allFinite() ||
      T_from_to.rotation.norm() < 1e-9) {
    return InvalidArgument(what + ": measurement is not finite or has a zero quaternion");
  }
  FLEETSLAM_RETURN_IF_ERROR(ValidateInformation<6>(information, what));
  std::string error;
  if (!loss.IsValid(&error)) return InvalidArgument(what + ": " + error);
  const Pose3d measurement{T_from_to.translation_m, T_from_to.rotation.normalized()};
  problem_->AddResidualBlock(RelativePoseError3d::Create(measurement, SqrtInformation<6>(information)),
                             MakeLossFunction(loss).release(), from->second.position, from->second.rotation,
                             to->second.position, to->second.rotation);
  edges_.push_back({from_id, to_id, measurement, information});
  return Status::Ok();
}

Status PoseGraph3d::SetNodeConstant(PoseGraphNodeId id, bool constant) {
  const auto node = nodes_.find(id);
  if (node == nodes_.end()) return NotFound("pose graph node " + std::to_string(id) + " does not exist");
  node->second.user_constant = constant;
  return Status::Ok();
}

StatusOr<PoseGraphSolveReport> PoseGraph3d::OptimizeIncremental() {
  return Solve(options_.incremental_max_iterations, options_.incremental_window_nodes);
}

StatusOr<PoseGraphSolveReport> PoseGraph3d::OptimizeFull() { return Solve(options_.full_max_iterations, 0); }

StatusOr<PoseGraphSolveReport> PoseGraph3d::Solve(int max_iterations, int window_nodes) {
  if (nodes_.empty()) return FailedPrecondition("pose graph is empty");
  bool any_user_constant = false;
  for (const auto& [id, node] : nodes_) any_user_constant = any_user_constant || node.user_constant;
  const bool fix_first = options_.gauge == PoseGraphSolverOptions::Gauge::kFixFirstNode ||
                         (options_.gauge == PoseGraphSolverOptions::Gauge::kAuto && !any_user_constant);
  const std::size_t window_start = WindowStart(insertion_order_.size(), window_nodes);
  for (std::size_t k = 0; k < insertion_order_.size(); ++k) {
    Node& node = nodes_.at(insertion_order_[k]);
    const bool constant = node.user_constant || (fix_first && k == 0) || k < window_start;
    for (double* block : {node.position, node.rotation}) {
      if (constant) {
        problem_->SetParameterBlockConstant(block);
      } else {
        problem_->SetParameterBlockVariable(block);
      }
    }
  }
  return SolvePoseGraph(options_, max_iterations, problem_.get());
}

StatusOr<Pose3d> PoseGraph3d::Pose(PoseGraphNodeId id) const {
  const auto node = nodes_.find(id);
  if (node == nodes_.end()) return NotFound("pose graph node " + std::to_string(id) + " does not exist");
  return NodePose(node->second.position, node->second.rotation);
}

std::map<PoseGraphNodeId, Pose3d> PoseGraph3d::Poses() const {
  std::map<PoseGraphNodeId, Pose3d> poses;
  for (const auto& [id, node] : nodes_) poses.emplace_hint(poses.end(), id, NodePose(node.position, node.rotation));
  return poses;
}

PoseGraphData PoseGraph3d::ToPoseGraphData() const {
  PoseGraphData data;
  data.dimension = 3;
  data.poses_3d = Poses();
  data.edges_3d = edges_;
  for (const auto& [id, node] : nodes_) {
    if (node.user_constant) data.fixed_ids.insert(id);
  }
  return data;
}

}  // namespace fleetslam
