#include "core/engine/vehicle_session.h"

#include <utility>
#include <variant>

namespace fleetslam {
namespace {

// The planar pose as a 3D one: the vehicle frame's origin on the world's z = 0 plane, rotated by yaw about z.
Eigen::Isometry3d To3d(const Rigid2d& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translate(Eigen::Vector3d(T.x_m(), T.y_m(), 0.0));
  out.rotate(Eigen::AngleAxisd(T.yaw_rad(), Eigen::Vector3d::UnitZ()));
  return out;
}

std::chrono::milliseconds EnqueueTimeout(const EngineOptions& options) {
  return std::chrono::milliseconds(options.enqueue_timeout_ms);
}

VehicleMerge MakeMerge(const VehicleDescription& vehicle, const EngineOptions& options, bool pose_graph) {
  if (vehicle.mode == SessionMode::kLocalization) return VehicleMerge(vehicle.vehicle_id, "localization");
  // Merging places a pose graph's solution; without one, the world alignment alone places the vehicle.
  if (!pose_graph) return VehicleMerge(vehicle.vehicle_id, "alignment");
  if (!options.merge.enabled) return VehicleMerge(vehicle.vehicle_id, std::unique_ptr<MapMergeSearch>());
  auto search = MapMergeSearch::Create(options.merge.search);  // options were validated with the engine's
  return VehicleMerge(vehicle.vehicle_id, search.ok() ? std::move(*search) : nullptr);
}

}  // namespace

VehicleSession::VehicleSession(const VehicleDescription& vehicle, std::shared_ptr<FleetMap> map,
                               TrajectoryBuilder builder, std::unique_ptr<TrajectoryGraph> graph,
                               const EngineOptions& options)
    : vehicle_(vehicle),
      map_(std::move(map)),
      options_(options),
      queue_(vehicle.vehicle_id, options.queue_capacity_per_vehicle, EnqueueTimeout(options), options.limits.max_seq_gap),
      pipeline_(vehicle, std::move(builder), options),
      optimizer_(graph ? std::make_unique<TrajectoryOptimizer>(std::move(graph)) : nullptr),
      merge_(MakeMerge(vehicle, options, optimizer_ != nullptr)) {}

VehicleSession::VehicleSession(const VehicleDescription& vehicle, std::shared_ptr<FleetMap> map,
                               TrajectoryBuilder builder, const EngineOptions& options, TrajectoryRecord record,
                               const SessionCounters& counters)
    : vehicle_(vehicle),
      map_(std::move(map)),
      options_(options),
      restored_(std::move(record)),
      queue_(vehicle.vehicle_id, options.queue_capacity_per_vehicle, EnqueueTimeout(options), options.limits.max_seq_gap),
      pipeline_(vehicle, std::move(builder), options),
      merge_(vehicle.vehicle_id, "saved") {
  queue_.Restore(counters);
}

EngineEvents VehicleSession::Process(const SensorMessage& message) {
  EngineEvents events;
  PipelineStep step = pipeline_.Process(message);
  events.pose = PoseEvent{id(), step.pose, message.seq};
  if (!localization() && merge_.Resolve(pipeline_.alignment_state(), map_.get())) events.maps.push_back(map_->Rebuild());
  // A vehicle in its own frame has no place in the map yet (vehicle_merge.h).
  const bool into_map = !localization() && merge_.in_map_frame();
  if (into_map) {
    if (step.boundaries) map_->AddBoundaryFrame(id(), *step.boundaries);
    if (auto inserted = map_->InsertRays(step.rays_world)) events.maps.push_back(std::move(*inserted));
  }
  if (auto rebuilt = AdvanceGraph(/*full=*/false)) events.maps.push_back(std::move(*rebuilt));
  if (step.map_cloud && merge_.in_map_frame()) {  // a localising vehicle is in the map frame
    // The vehicle's pose at the cloud's stamp (the newest message): CurrentPose() after the message.
    pipeline_.CountCloudInserted(InsertIntoOctoMap(std::get<PointCloud>(message.payload), step.pose.T_world_vehicle));
  }
  if (step.boundaries) events.boundaries = BoundaryEvent{id(), std::move(*step.boundaries)};
  pipeline_.Publish(message.seq);
  queue_.MarkProcessed(message.seq);
  return events;
}

EngineEvents VehicleSession::FinishOpenCycle() {
  EngineEvents events;
  const std::vector<Ray> rays_world = pipeline_.Flush();
  if (!localization() && merge_.Resolve(pipeline_.alignment_state(), map_.get())) events.maps.push_back(map_->Rebuild());
  if (!localization() && merge_.in_map_frame()) {
    if (auto inserted = map_->InsertRays(rays_world)) events.maps.push_back(std::move(*inserted));
  }
  if (auto rebuilt = AdvanceGraph(/*full=*/false)) events.maps.push_back(std::move(*rebuilt));
  pipeline_.Publish(std::nullopt);
  return events;
}

std::optional<MapEvent> VehicleSession::AdvanceGraph(bool full) {
  if (!optimizer_) {  // pose graph disabled: local SLAM's nodes have no taker
    pipeline_.TakeGraphInput();
    return std::nullopt;
  }
  FleetMap* share = localization() ? nullptr : map_.get();  // a localising vehicle has no share in the map
  TrajectoryOptimizer::PeerSource peers;
  // Only in a frame the map decided (root, GNSS, a merge): with merging disabled a vehicle without GNSS is
  // placed at its odometry frame, where another vehicle's submaps are not where they look.
  const bool fleet_closures = full ? options_.merge.final_fleet_closures() : options_.merge.live_fleet_closures();
  if (share != nullptr && fleet_closures && merge_.in_map_frame()) {
    peers = [this] {
      // A vehicle placed by GNSS takes none: each solve holds the other vehicle's submaps constant, which would
      // override its own GNSS priors by the other's GNSS error (docs/fleet.md); that needs the joint solve.
      if (pipeline_.alignment_state() == AlignmentState::kAligned) return std::vector<VehicleSubmap>();
      return map_->MergeTargets(id());
    };
  }
  const auto step = optimizer_->Advance(&pipeline_, share, id(), full, peers);
  if (step && share != nullptr && merge_.AfterStep(*step, optimizer_.get(), &pipeline_, share)) {
    // Merged: the share's history joins the map at once.
    pipeline_.Publish(std::nullopt);
    return map_->Rebuild();
  }
  if (full) pipeline_.Publish(std::nullopt);
  if (!step || share == nullptr || !step->solved || full) return std::nullopt;
  if (!optimizer_->AssemblyDue(*step, options_.pose_graph.map_rebuild_interval_s)) return std::nullopt;
  auto event = map_->RebuildWithinBudget(options_.pose_graph.map_rebuild_max_busy_fraction);
  if (event) optimizer_->RecordAssembly(*step);
  return event;
}

OctoInsertCounts VehicleSession::InsertIntoOctoMap(const PointCloud& cloud, const Rigid2d& T_world_vehicle) {
  const PointCloudMount* mount = vehicle_.rig.FindPointCloud(cloud.sensor_id);  // Accept validated the id
  if (mount == nullptr || !map_->has_octomap()) return {};
  const Eigen::Isometry3d T_world_sensor = To3d(T_world_vehicle) * mount->T_vehicle_sensor;
  std::vector<Eigen::Vector3d> points_world_m;
  points_world_m.reserve(cloud.points_m.size());
  for (const Eigen::Vector3f& p_sensor_m : cloud.points_m) points_world_m.push_back(T_world_sensor * p_sensor_m.cast<double>());
  return map_->InsertPointCloud(T_world_sensor.translation(), points_world_m);
}

SavedVehicle VehicleSession::Capture() const {
  SavedVehicle saved;
  saved.vehicle = vehicle_;
  const IngestQueue::State queue = queue_.state();
  saved.counters = queue.counters;
  saved.finished = queue.finished;
  if (restored_) {
    static_cast<TrajectoryRecord&>(saved) = *restored_;
    return saved;
  }
  const PoseGraphData graph = optimizer_ ? optimizer_->ToPoseGraphData() : PoseGraphData{};
  static_cast<TrajectoryRecord&>(saved) = pipeline_.Record();
  saved.pose_graph = graph;
  return saved;
}

}  // namespace fleetslam
