#include "core/engine/trajectory_optimizer.h"

#include <algorithm>
#include <utility>

#include "core/common/time.h"

namespace fleetslam {
namespace {

TrajectoryGraphSnapshot InFrame(const Rigid2d& T_map_frame, TrajectoryGraphSnapshot snapshot) {
  for (Rigid2d& T : snapshot.T_world_node) T = T_map_frame * T;
  for (auto& [index, T] : snapshot.T_world_submap) T = T_map_frame * T;
  snapshot.T_world_local = T_map_frame * snapshot.T_world_local;
  return snapshot;
}

}  // namespace

TrajectoryOptimizer::TrajectoryOptimizer(std::unique_ptr<TrajectoryGraph> graph) : graph_(std::move(graph)) {
  MutexLock lock(&counters_mu_);
  counters_ = graph_->counters();  // not yet shared
}

std::optional<TrajectoryOptimizer::Step> TrajectoryOptimizer::Advance(VehiclePipeline* pipeline, FleetMap* map,
                                                                      const std::string& vehicle_id, bool full,
                                                                      const PeerSource& peers) {
  MutexLock lock(&mu_);
  GraphInput input = pipeline->TakeGraphInput();
  if (input.nodes.empty() && input.finished.empty() && !full && (graph_->started() || !input.T_world_local)) {
    return std::nullopt;
  }
  Step step;
  for (const TrajectoryGraphNodeInput& n : input.nodes) step.newest_node_ns = std::max(step.newest_node_ns, n.node.stamp_ns);
  const bool was_started = graph_->started();
  for (const TrajectoryGraphNodeInput& n : input.nodes) graph_->AddNode(n);
  graph_->AddFinishedSubmaps(input.finished);
  if (input.T_world_local && !was_started) {
    if (Status st = graph_->Start(*input.T_world_local); !st.ok()) {
      PublishCounters();
      return std::nullopt;
    }
  }
  if (peers && graph_->started() && (full || graph_->SolveDue())) {
    std::vector<VehicleSubmap> in_own_frame = peers();
    const Rigid2d T_frame_map = T_map_frame_.inverse();
    for (VehicleSubmap& peer : in_own_frame) peer.T_world_submap = T_frame_map * peer.T_world_submap;
    graph_->UpdatePeerSubmaps(in_own_frame);
  }
  if (full) {
    step.solved = graph_->OptimizeFull().ok() && graph_->started();
  } else {
    const auto due = graph_->OptimizeIfDue();
    step.solved = due.ok() && *due;
  }
  step.snapshot = InFrame(T_map_frame_, graph_->Snapshot());
  if (step.solved) pipeline->SetGraphSnapshot(step.snapshot);
  if (map != nullptr) map->UpdateShare(vehicle_id, input.nodes, input.finished, step.snapshot);
  step.nodes = std::move(input.nodes);
  step.finished = std::move(input.finished);
  PublishCounters();
  return step;
}

void TrajectoryOptimizer::PlaceInMap(const Rigid2d& T_map_frame, VehiclePipeline* pipeline, FleetMap* map,
                                     const std::string& vehicle_id) {
  MutexLock lock(&mu_);
  T_map_frame_ = T_map_frame;
  const TrajectoryGraphSnapshot snapshot = InFrame(T_map_frame_, graph_->Snapshot());
  pipeline->SetGraphSnapshot(snapshot);
  if (map != nullptr) map->UpdateShare(vehicle_id, {}, {}, snapshot);
}

bool TrajectoryOptimizer::AssemblyDue(const Step& step, double interval_s) const {
  MutexLock lock(&mu_);
  const int64_t newest_ns = step.nodes.empty() ? last_rebuild_stamp_ns_ : step.newest_node_ns;
  return NanosToSeconds(newest_ns - last_rebuild_stamp_ns_) >= interval_s;
}

void TrajectoryOptimizer::RecordAssembly(const Step& step) {
  MutexLock lock(&mu_);
  if (!step.nodes.empty()) last_rebuild_stamp_ns_ = step.newest_node_ns;
}

void TrajectoryOptimizer::PublishCounters() {
  MutexLock lock(&counters_mu_);
  counters_ = graph_->counters();
}

TrajectoryGraphCounters TrajectoryOptimizer::counters() const {
  MutexLock lock(&counters_mu_);
  return counters_;
}

TrajectoryGraphDiagnostics TrajectoryOptimizer::Diagnostics() const {
  MutexLock lock(&mu_);
  return graph_->Diagnostics();
}

PoseGraphData TrajectoryOptimizer::ToPoseGraphData() const {
  MutexLock lock(&mu_);
  if (!graph_->started()) return {};
  PoseGraphData data = graph_->ToPoseGraphData();
  for (auto& [id, T] : data.poses_2d) T = T_map_frame_ * T;  // the factors are relative: frame-free
  return data;
}

}  // namespace fleetslam
