#include "core/engine/vehicle_merge.h"

#include <algorithm>
#include <utility>

#include "core/common/time.h"

namespace fleetslam {

VehicleMerge::VehicleMerge(std::string vehicle_id, std::unique_ptr<MapMergeSearch> search)
    : vehicle_id_(std::move(vehicle_id)), search_(std::move(search)) {}

VehicleMerge::VehicleMerge(std::string vehicle_id, const std::string& method) : vehicle_id_(std::move(vehicle_id)) {
  MutexLock lock(&mu_);
  status_.frame = "map";
  status_.method = method;
  status_.merged_at_data_s = 0.0;
  in_map_frame_.store(true, std::memory_order_release);
}

bool VehicleMerge::Resolve(AlignmentState alignment, FleetMap* map) {
  if (in_map_frame() || alignment == AlignmentState::kWaiting) return false;
  const bool gnss = alignment == AlignmentState::kAligned;
  {
    MutexLock lock(&mu_);
    if (status_.frame != "pending") return false;
  }
  if (!search_) {  // merging disabled: the alignment's frame is the map's
    Join(map, gnss ? "gnss" : "odometry");
    return held_out_;
  }
  std::string method;
  switch (map->ResolveFrame(vehicle_id_, gnss, &method)) {
    case FleetMap::FrameDecision::kMapFrame:
      Join(map, method);
      return held_out_;
    case FleetMap::FrameDecision::kPending:
      return false;
    case FleetMap::FrameDecision::kOwnFrame: {
      MutexLock lock(&mu_);
      status_.frame = "own";
      return false;
    }
  }
  return false;
}

bool VehicleMerge::AfterStep(const TrajectoryOptimizer::Step& step, TrajectoryOptimizer* optimizer,
                             VehiclePipeline* pipeline, FleetMap* map) {
  for (const TrajectoryGraphNodeInput& n : step.nodes) {
    if (!first_node_ns_) first_node_ns_ = n.node.stamp_ns;
    newest_node_ns_ = std::max(newest_node_ns_, n.node.stamp_ns);
  }
  if (in_map_frame()) return false;
  if (!step.nodes.empty()) held_out_ = true;
  if (Resolve(pipeline->alignment_state(), map)) return true;  // the map root decided meanwhile
  if (!search_ || in_map_frame()) return false;
  {
    MutexLock lock(&mu_);
    if (status_.frame != "own") return false;
  }
  // In its own frame: try each new finished submap once the graph has a solution to place it (they come with
  // the node that finished them, or at the end of the trajectory on their own).
  for (const TrajectoryGraphNodeInput& n : step.nodes) {
    pending_queries_.insert(pending_queries_.end(), n.node.finished.begin(), n.node.finished.end());
  }
  pending_queries_.insert(pending_queries_.end(), step.finished.begin(), step.finished.end());
  if (pending_queries_.empty() || step.snapshot.optimizations == 0) return false;
  Attempt(step, map);
  if (!search_->decision()) return false;
  optimizer->PlaceInMap(search_->decision()->T_map_frame, pipeline, map, vehicle_id_);
  Join(map, "place_recognition");
  return true;
}

void VehicleMerge::Attempt(const TrajectoryOptimizer::Step& step, FleetMap* map) {
  const std::vector<MergeTargetSubmap> targets = map->MergeTargets(vehicle_id_);
  std::vector<std::shared_ptr<const Submap2d>> queries;
  queries.swap(pending_queries_);
  for (const std::shared_ptr<const Submap2d>& submap : queries) {
    const auto pose = step.snapshot.T_world_submap.find(submap->index());
    if (pose == step.snapshot.T_world_submap.end()) {
      pending_queries_.push_back(submap);  // not in the solution yet: the next step's
      continue;
    }
    const auto attempt = search_->Attempt({submap, pose->second}, targets, step.snapshot.T_world_submap);
    MutexLock lock(&mu_);
    if (!attempt.ok()) {
      status_.last_rejection = attempt.status().message();
      continue;
    }
    ++status_.attempts;
    status_.total_attempt_ms += attempt->compute_ms;
    status_.max_attempt_ms = std::max(status_.max_attempt_ms, attempt->compute_ms);
    if (attempt->candidate) ++status_.candidates;
    status_.last_rejection = attempt->rejection;
    if (search_->decision()) break;
  }
}

void VehicleMerge::Join(FleetMap* map, const std::string& method) {
  map->AdmitToMapFrame(vehicle_id_);
  MutexLock lock(&mu_);
  status_.frame = "map";
  status_.method = method;
  status_.merged_at_data_s = first_node_ns_ ? NanosToSeconds(newest_node_ns_ - *first_node_ns_) : 0.0;
  if (search_ && search_->decision()) {
    const MergeDecision& d = *search_->decision();
    const MergeCandidate& c = d.agreeing.front();
    status_.T_map_frame = d.T_map_frame;
    status_.covariance = d.covariance;
    status_.matched_vehicle_id = c.target_vehicle_id;
    status_.search_score = c.search_score;
    status_.icp_inlier_fraction = c.icp_inlier_fraction;
    status_.T_map_frame_search = c.ImpliedFrame(c.T_target_query_search);
    status_.T_map_frame_icp = c.ImpliedFrame(c.T_target_query_icp);
    status_.agreeing_matches = d.agreeing.size();
  }
  in_map_frame_.store(true, std::memory_order_release);
}

MergeStatusInfo VehicleMerge::Status() const {
  MutexLock lock(&mu_);
  return status_;
}

}  // namespace fleetslam
