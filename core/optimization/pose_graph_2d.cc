#include "core/optimization/pose_graph_2d.h"

#include <ceres/loss_function.h>
#include <ceres/solver.h>

#include <string>

#include "core/optimization/information_matrix.h"
#include "core/optimization/position_prior_error_2d.h"
#include "core/optimization/relative_pose_error_2d.h"

namespace fleetslam {
namespace {

const char* KindName(RelativePoseKind kind) {
  switch (kind) {
    case RelativePoseKind::kOdometry: return "odometry";
    case RelativePoseKind::kScanMatch: return "scan match";
    case RelativePoseKind::kLoopClosure: return "loop closure";
  }
  return "relative pose";
}

ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one Pose2Manifold owned by PoseGraph2d
  return options;
}

}  // namespace

StatusOr<std::unique_ptr<PoseGraph2d>> PoseGraph2d::Create(const PoseGraphSolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("pose graph options: " + error);
  return std::unique_ptr<PoseGraph2d>(new PoseGraph2d(options));
}

PoseGraph2d::PoseGraph2d(const PoseGraphSolverOptions& options)
    : options_(options), problem_(std::make_unique<ceres::Problem>(ProblemOptions())) {}

Status PoseGraph2d::AddNode(PoseGraphNodeId id, const Rigid2d& T_world_node, PoseGraphNodeKind kind) {
  if (nodes_.count(id) > 0) return AlreadyExists("pose graph node " + std::to_string(id) + " already exists");
  if (!T_world_node.translation().allFinite() || !std::isfinite(T_world_node.yaw_rad())) {
    return InvalidArgument("pose graph node " + std::to_string(id) + ": pose is not finite");
  }
  Node& node = nodes_[id];
  node.pose[0] = T_world_node.x_m();
  node.pose[1] = T_world_node.y_m();
  node.pose[2] = T_world_node.yaw_rad();
  node.kind = kind;
  problem_->AddParameterBlock(node.pose, 3, &manifold_);
  insertion_order_.push_back(id);
  return Status::Ok();
}

Status PoseGraph2d::AddRelativePose(RelativePoseKind kind, PoseGraphNodeId from_id, PoseGraphNodeId to_id,
                                    const Rigid2d& T_from_to, const Eigen::Matrix3d& information,
                                    const RobustLossOptions& loss) {
  const std::string what = std::string(KindName(kind)) + " " + std::to_string(from_id) + " -> " + std::to_string(to_id);
  const auto from = nodes_.find(from_id);
  const auto to = nodes_.find(to_id);
  if (from == nodes_.end() || to == nodes_.end()) return NotFound(what + ": unknown node");
  if (from_id == to_id) return InvalidArgument(what + ": a node cannot be related to itself");
  if (!T_from_to.translation().allFinite() || !std::isfinite(T_from_to.yaw_rad())) {
    return InvalidArgument(what + ": measurement is not finite");
  }
  FLEETSLAM_RETURN_IF_ERROR(ValidateInformation<3>(information, what));
  std::string error;
  if (!loss.IsValid(&error)) return InvalidArgument(what + ": " + error);
  Factor factor;
  factor.kind = kind;
  factor.own_loss = loss;
  factor.loss = new ceres::LossFunctionWrapper(MakeLossFunction(LossInForce(factor)).release(), ceres::TAKE_OWNERSHIP);
  factor.residual_block =
      problem_->AddResidualBlock(RelativePoseError2d::Create(T_from_to, SqrtInformation<3>(information)), factor.loss,
                                 from->second.pose, to->second.pose);
  factors_.push_back(factor);
  edges_.push_back({from_id, to_id, T_from_to, information});
  return Status::Ok();
}

const RobustLossOptions& PoseGraph2d::LossInForce(const Factor& factor) const {
  const auto it = loss_overrides_.find(factor.kind);
  return it != loss_overrides_.end() ? it->second : factor.own_loss;
}

Status PoseGraph2d::OverrideLoss(RelativePoseKind kind, const std::optional<RobustLossOptions>& loss) {
  std::string error;
  if (loss && !loss->IsValid(&error)) return InvalidArgument(std::string(KindName(kind)) + " loss: " + error);
  if (loss) {
    loss_overrides_[kind] = *loss;
  } else {
    loss_overrides_.erase(kind);
  }
  for (Factor& factor : factors_) {
    if (factor.kind == kind) factor.loss->Reset(MakeLossFunction(LossInForce(factor)).release(), ceres::TAKE_OWNERSHIP);
  }
  return Status::Ok();
}

std::vector<PoseGraph2d::FactorResidual> PoseGraph2d::Residuals(RelativePoseKind kind) const {
  std::vector<FactorResidual> out;
  for (std::size_t k = 0; k < factors_.size(); ++k) {
    const Factor& factor = factors_[k];
    if (factor.kind != kind) continue;
    double cost = 0.0;
    if (!problem_->EvaluateResidualBlock(factor.residual_block, /*apply_loss_function=*/false, &cost, nullptr, nullptr)) {
      continue;
    }
    FactorResidual r;
    r.from_id = edges_[k].from_id;
    r.to_id = edges_[k].to_id;
    r.chi2 = 2.0 * cost;  // Ceres' cost is half the squared norm
    r.weight = RobustLossWeight(LossInForce(factor), r.chi2);
    out.push_back(r);
  }
  return out;
}

Status PoseGraph2d::AddPositionPrior(PoseGraphNodeId id, const Eigen::Vector2d& p_world_antenna_m,
                                     const Eigen::Matrix2d& information, const Eigen::Vector2d& p_node_antenna_m,
                                     const RobustLossOptions& loss) {
  const std::string what = "position prior on node " + std::to_string(id);
  const auto node = nodes_.find(id);
  if (node == nodes_.end()) return NotFound(what + ": unknown node");
  if (!p_world_antenna_m.allFinite() || !p_node_antenna_m.allFinite()) {
    return InvalidArgument(what + ": position is not finite");
  }
  FLEETSLAM_RETURN_IF_ERROR(ValidateInformation<2>(information, what));
  std::string error;
  if (!loss.IsValid(&error)) return InvalidArgument(what + ": " + error);
  problem_->AddResidualBlock(
      PositionPriorError2d::Create(p_world_antenna_m, p_node_antenna_m, SqrtInformation<2>(information)),
      MakeLossFunction(loss).release(), node->second.pose);
  ++position_prior_count_[id];
  ++num_position_priors_;
  return Status::Ok();
}

Status PoseGraph2d::SetNodeConstant(PoseGraphNodeId id, bool constant) {
  const auto node = nodes_.find(id);
  if (node == nodes_.end()) return NotFound("pose graph node " + std::to_string(id) + " does not exist");
  node->second.user_constant = constant;
  return Status::Ok();
}

Status PoseGraph2d::SetNodePose(PoseGraphNodeId id, const Rigid2d& T_world_node) {
  const auto node = nodes_.find(id);
  if (node == nodes_.end()) return NotFound("pose graph node " + std::to_string(id) + " does not exist");
  if (!T_world_node.translation().allFinite() || !std::isfinite(T_world_node.yaw_rad())) {
    return InvalidArgument("pose graph node " + std::to_string(id) + ": pose is not finite");
  }
  node->second.pose[0] = T_world_node.x_m();
  node->second.pose[1] = T_world_node.y_m();
  node->second.pose[2] = T_world_node.yaw_rad();
  return Status::Ok();
}

StatusOr<PoseGraphSolveReport> PoseGraph2d::OptimizeIncremental() {
  return Solve(options_.incremental_max_iterations, options_.incremental_window_nodes);
}

StatusOr<PoseGraphSolveReport> PoseGraph2d::OptimizeFull() { return Solve(options_.full_max_iterations, 0); }

StatusOr<PoseGraphSolveReport> PoseGraph2d::Solve(int max_iterations, int window_nodes) {
  if (nodes_.empty()) return FailedPrecondition("pose graph is empty");
  bool any_user_constant = false;
  for (const auto& [id, node] : nodes_) any_user_constant = any_user_constant || node.user_constant;
  const bool fix_first = options_.gauge == PoseGraphSolverOptions::Gauge::kFixFirstNode ||
                         (options_.gauge == PoseGraphSolverOptions::Gauge::kAuto && !any_user_constant &&
                          position_prior_count_.size() < 2);
  const std::size_t window_start = WindowStart(insertion_order_.size(), window_nodes);
  // Gauge and window: held constant for this solve only. Constant blocks are O(1) to set.
  for (std::size_t k = 0; k < insertion_order_.size(); ++k) {
    Node& node = nodes_.at(insertion_order_[k]);
    const bool constant = node.user_constant || (fix_first && k == 0) || k < window_start;
    if (constant) {
      problem_->SetParameterBlockConstant(node.pose);
    } else {
      problem_->SetParameterBlockVariable(node.pose);
    }
  }
  return SolvePoseGraph(options_, max_iterations, problem_.get());
}

StatusOr<Rigid2d> PoseGraph2d::Pose(PoseGraphNodeId id) const {
  const auto node = nodes_.find(id);
  if (node == nodes_.end()) return NotFound("pose graph node " + std::to_string(id) + " does not exist");
  return Rigid2d({node->second.pose[0], node->second.pose[1]}, node->second.pose[2]);
}

std::map<PoseGraphNodeId, Rigid2d> PoseGraph2d::Poses() const {
  std::map<PoseGraphNodeId, Rigid2d> poses;
  for (const auto& [id, node] : nodes_)
    poses.emplace_hint(poses.end(), id, Rigid2d({node.pose[0], node.pose[1]}, node.pose[2]));
  return poses;
}

PoseGraphData PoseGraph2d::ToPoseGraphData() const {
  PoseGraphData data;
  data.dimension = 2;
  data.poses_2d = Poses();
  data.edges_2d = edges_;
  for (const auto& [id, node] : nodes_) {
    if (node.user_constant) data.fixed_ids.insert(id);
  }
  return data;
}

}  // namespace fleetslam
