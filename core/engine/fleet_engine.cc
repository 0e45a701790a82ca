#include "core/engine/fleet_engine.h"

#include <utility>

#include "core/engine/pose_graph_export.h"
#include "core/sensor/message_validation.h"

namespace fleetslam {
namespace {

Status VehicleNotFound(const std::string& vehicle_id) {
  return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
}

}  // namespace

FleetEngine::FleetEngine(const EngineOptions& options)
    : options_(options),
      registry_(options_),
      warning_monitor_(options_.merged_view.warning_interval_s),
      pool_(options.worker_threads) {}

FleetEngine::~FleetEngine() { BeginShutdown(); }

bool FleetEngine::pose_graph_enabled() const {
  return options_.pose_graph.enabled && options_.trajectory.local_slam.enabled;
}

StatusOr<std::shared_ptr<VehicleSession>> FleetEngine::FindSession(const std::string& vehicle_id) const {
  auto s = registry_.Find(vehicle_id);
  if (!s) return VehicleNotFound(vehicle_id);
  return s;
}

StatusOr<std::shared_ptr<FleetMap>> FleetEngine::FindMap(const std::string& map_id) const {
  auto m = registry_.FindMap(map_id);
  if (!m) return NotFound("map \"" + map_id + "\" does not exist (no vehicle registered for it)");
  return m;
}

StatusOr<RegisterOutcome> FleetEngine::RegisterVehicle(const VehicleDescription& vehicle,
                                                       const std::optional<GeodeticOrigin>& map_origin) {
  FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(vehicle));
  // A localisation session takes the map's finished submaps as they are now (read before registering: it
  // reads the map's sessions).
  std::vector<WorldSubmap> prior_submaps;
  if (vehicle.mode == SessionMode::kLocalization && !registry_.Find(vehicle.vehicle_id)) {
    auto prior = LocalizationSubmaps(vehicle.map_id);
    if (!prior.ok()) return prior.status().WithContext("vehicle \"" + vehicle.vehicle_id + "\"");
    prior_submaps = std::move(*prior);
  }
  const auto make_session = [&](std::shared_ptr<FleetMap> map) -> StatusOr<std::shared_ptr<VehicleSession>> {
    auto builder = TrajectoryBuilder::Create(vehicle, options_.trajectory, map->origin(), options_.insertion);
    if (!builder.ok()) return builder.status().WithContext("vehicle \"" + vehicle.vehicle_id + "\"");
    std::unique_ptr<TrajectoryGraph> graph;
    if (pose_graph_enabled()) {
      auto created = TrajectoryGraph::Create(options_.pose_graph);
      if (!created.ok()) return created.status();
      graph = std::move(*created);
      graph->AddPriorSubmaps(prior_submaps);
    }
    return std::make_shared<VehicleSession>(vehicle, std::move(map), std::move(*builder), std::move(graph), options_);
  };
  auto outcome = registry_.Register(vehicle, map_origin.value_or(options_.default_origin), make_session);
  // The map's first vehicle is its root (vehicle_merge.h); taken after the registry's lock is released.
  if (outcome.ok() && outcome->created && vehicle.mode != SessionMode::kLocalization) {
    if (auto map = registry_.FindMap(vehicle.map_id)) map->RegisterVehicle(vehicle.vehicle_id);
  }
  return outcome;
}

std::vector<VehicleDescription> FleetEngine::ListVehicles(const std::string& map_id) const {
  std::vector<VehicleDescription> out;
  for (const auto& s : registry_.Sessions(map_id)) out.push_back(s->vehicle());
  return out;
}

StatusOr<uint64_t> FleetEngine::OpenStream(const std::string& vehicle_id) {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  return s->queue().OpenStream();
}

void FleetEngine::CloseStream(const std::string& vehicle_id) {
  if (auto s = registry_.Find(vehicle_id)) s->queue().CloseStream();
}

AcceptOutcome FleetEngine::Accept(const std::string& vehicle_id, SensorMessage message, Backpressure backpressure) {
  using Kind = AcceptOutcome::Kind;
  if (registry_.shutting_down()) return {Kind::kStreamError, Unavailable("the server is shutting down")};
  auto s = registry_.Find(vehicle_id);
  if (!s) return {Kind::kStreamError, VehicleNotFound(vehicle_id)};
  const auto validate = [&](const SensorMessage& m) { return ValidateSensorMessage(s->vehicle().rig, m, options_.limits); };
  const IngestQueue::Offered offered = s->queue().Offer(std::move(message), validate, backpressure);
  if (offered.schedule) pool_.Schedule([this, s] { ProcessSome(s); });
  return offered.outcome;
}

void FleetEngine::CountRejected(const std::string& vehicle_id) {
  if (auto s = registry_.Find(vehicle_id)) s->queue().CountRejected();
}

void FleetEngine::ProcessSome(const std::shared_ptr<VehicleSession>& s) {
  for (int n = 0; n < options_.max_batch_per_task; ++n) {
    std::optional<SensorMessage> message = s->queue().Pop();
    if (!message) break;
    EngineEvents events = s->Process(*message);
    AddWarnings(*s, &events);
    listeners_.Dispatch(events);
  }
  if (s->queue().EndBatch()) pool_.Schedule([this, s] { ProcessSome(s); });  // yield to other vehicles, then continue
}

StatusOr<SessionCounters> FleetEngine::GetCounters(const std::string& vehicle_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  return s->queue().counters();
}

StatusOr<SessionCounters> FleetEngine::WaitProcessed(const std::string& vehicle_id, std::chrono::milliseconds timeout) {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  return s->queue().WaitProcessed(timeout);
}

StatusOr<StampedPose2d> FleetEngine::GetPose(const std::string& vehicle_id, uint64_t* last_processed_seq,
                                             bool* optimized) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  if (s->restored()) {
    if (s->restored()->trajectory.empty()) return FailedPrecondition("vehicle \"" + vehicle_id + "\" was restored without poses");
    if (last_processed_seq) *last_processed_seq = s->queue().counters().last_processed_seq;
    if (optimized) *optimized = s->restored()->optimized;
    return s->restored()->trajectory.back();
  }
  const std::shared_ptr<const VehicleView> view = s->pipeline().view();
  if (!view || s->queue().counters().messages_processed == 0) {
    return FailedPrecondition("vehicle \"" + vehicle_id + "\" has no processed data yet");
  }
  if (last_processed_seq) *last_processed_seq = view->last_processed_seq;
  if (optimized) *optimized = view->optimized;
  return view->pose;
}

StatusOr<std::vector<StampedPose2d>> FleetEngine::GetTrajectory(const std::string& vehicle_id, bool* optimized) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  if (s->restored()) {
    if (optimized) *optimized = s->restored()->optimized;
    return s->restored()->trajectory;
  }
  return s->pipeline().Trajectory(optimized);
}

StatusOr<std::vector<WorldObject>> FleetEngine::GetDynamicObjects(const std::string& vehicle_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  return s->pipeline().Objects();
}

StatusOr<GridRaster> FleetEngine::GetMap(const std::string& map_id, const std::optional<WorldRegion>& region,
                                         double resolution_m) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto m, FindMap(map_id));
  return m->Raster(region, resolution_m);
}

StatusOr<std::string> FleetEngine::ExportOctoMap(const std::string& map_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto m, FindMap(map_id));
  return m->ExportOctoMap();
}

StatusOr<GridRaster> FleetEngine::GetLiveMap(const std::string& vehicle_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  return s->pipeline().LiveRaster();
}

StatusOr<BoundaryFrameResult> FleetEngine::GetRoadBoundaries(const std::string& vehicle_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  if (!options_.road_boundaries_enabled) {
    return FailedPrecondition("road-boundary detection is disabled (engine.road_boundaries.enabled)");
  }
  auto frame = s->pipeline().LatestBoundaries();
  if (!frame) {
    return FailedPrecondition("vehicle \"" + vehicle_id +
                              "\" has no road-boundary frame yet (it needs mapped radar data in the world frame)");
  }
  return std::move(*frame);
}

StatusOr<std::vector<FusedBoundary>> FleetEngine::GetMapBoundaries(const std::string& map_id,
                                                                   const std::optional<WorldRegion>& region) const {
  FLEETSLAM_ASSIGN_OR_RETURN(auto m, FindMap(map_id));
  return m->Boundaries(region);
}

std::vector<VehicleStatusInfo> FleetEngine::GetVehicleStatus() const {
  std::vector<VehicleStatusInfo> out;
  for (const auto& s : registry_.Sessions()) {
    VehicleStatusInfo info;
    info.vehicle = s->vehicle();
    info.restored = s->restored().has_value();
    const IngestQueue::State queue = s->queue().state();
    info.finished = queue.finished;
    info.streaming = queue.streaming;
    info.counters = queue.counters;
    info.queue_depth = queue.depth;
    if (s->optimizer()) info.pose_graph = s->optimizer()->counters();
    const std::shared_ptr<const VehicleView> view = s->pipeline().view();
    const VehicleView fresh;  // before the first message
    const VehicleView& v = view ? *view : fresh;
    info.builder = v.builder;
    info.local_slam = v.local_slam;
    info.boundaries = v.boundaries;
    info.point_cloud_map = v.point_cloud_map;
    info.world_alignment = view ? v.world_alignment : AlignmentStateName(AlignmentState::kWaiting);
    info.merge = s->merge_status();
    if (s->restored()) {
      info.optimized = s->restored()->optimized;
      info.scans_processed = s->restored()->scans_processed;
      info.detections_inserted = s->restored()->detections_inserted;
      info.distance_travelled_m = s->restored()->distance_travelled_m;
    } else {
      info.optimized = v.optimized;
      info.scans_processed = v.builder.scans;
      info.detections_inserted = v.builder.detections_inserted;
      info.distance_travelled_m = v.distance_travelled_m;
    }
    out.push_back(std::move(info));
  }
  return out;
}

std::vector<MapStatusInfo> FleetEngine::GetMapStatus() const {
  std::vector<MapStatusInfo> out;
  for (const auto& m : registry_.Maps()) out.push_back(m->Status());
  return out;
}

StatusOr<SessionCounters> FleetEngine::FinishTrajectory(const std::string& vehicle_id, std::chrono::milliseconds timeout) {
  FLEETSLAM_ASSIGN_OR_RETURN(auto s, FindSession(vehicle_id));
  s->queue().Finish();
  auto counters = s->queue().WaitProcessed(timeout);
  if (!counters.ok()) return counters;
  // Nothing more arrives: process the radar cycle still open in the pipeline.
  EngineEvents events = s->FinishOpenCycle();
  AddWarnings(*s, &events);
  listeners_.Dispatch(events);
  warning_monitor_.Forget(vehicle_id);  // a later trajectory of the same id starts afresh
  return counters;
}

StatusOr<std::vector<std::shared_ptr<VehicleSession>>> FleetEngine::PoseGraphSessions(const std::string& map_id) const {
  FLEETSLAM_RETURN_IF_ERROR(FindMap(map_id).status());
  if (!pose_graph_enabled()) {
    return FailedPrecondition("the pose graph is disabled (engine.pose_graph.enabled, engine.local_slam.enabled)");
  }
  return registry_.Sessions(map_id);
}

StatusOr<std::vector<WorldSubmap>> FleetEngine::LocalizationSubmaps(const std::string& map_id) const {
  if (!pose_graph_enabled()) {
    return FailedPrecondition("vehicle.mode: localization matches against the map's submaps and needs the pose "
                              "graph (engine.pose_graph.enabled, engine.local_slam.enabled)");
  }
  const auto m = registry_.FindMap(map_id);
  if (!m) {
    return NotFound("vehicle.map_id: map \"" + map_id + "\" does not exist; localization does not create a map "
                    "(load a saved state with LoadState, or map it first)");
  }
  // The finished mapping trajectories' submaps: a trajectory still being mapped would move under the session.
  std::vector<std::string> finished;
  for (const auto& s : registry_.Sessions(map_id)) {
    if (!s->localization() && s->queue().finished()) finished.push_back(s->id());
  }
  std::vector<WorldSubmap> out = m->FinishedSubmapsOf(finished);
  if (out.empty()) {
    return FailedPrecondition("vehicle.mode: map \"" + map_id + "\" has no finished submaps to localize in (finish "
                              "a mapping vehicle's trajectory, or load a saved state)");
  }
  return out;
}

Status FleetEngine::RunFinalOptimization(const std::string& map_id, std::chrono::milliseconds timeout) {
  FLEETSLAM_ASSIGN_OR_RETURN(const auto sessions, PoseGraphSessions(map_id));
  for (const auto& s : sessions) FLEETSLAM_RETURN_IF_ERROR(s->queue().WaitProcessed(timeout).status());
  // With fleet closures each vehicle's solve holds the others' submaps where their latest solution put them
  // (TrajectoryGraph::UpdatePeerSubmaps): a second round lets the vehicles solved first answer the later ones'
  // final solutions (block coordinate descent over the map's graph).
  const int rounds = options_.merge.final_fleet_closures() && sessions.size() > 1 ? 2 : 1;
  for (int round = 0; round < rounds; ++round) {
    for (const auto& s : sessions) s->AdvanceGraph(/*full=*/true);
  }
  // One assembly once every vehicle's final solution is in.
  FLEETSLAM_ASSIGN_OR_RETURN(const auto m, FindMap(map_id));
  EngineEvents events;
  events.maps.push_back(m->Rebuild());
  listeners_.Dispatch(events);
  return Status::Ok();
}

StatusOr<std::string> FleetEngine::ExportPoseGraph(const std::string& map_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(const auto sessions, PoseGraphSessions(map_id));
  std::vector<std::pair<std::string, PoseGraphData>> graphs;
  for (const auto& s : sessions) {
    if (s->restored()) {
      graphs.emplace_back(s->id(), s->restored()->pose_graph);
    } else if (s->optimizer()) {
      PoseGraphData data = s->optimizer()->ToPoseGraphData();
      if (!data.poses_2d.empty()) graphs.emplace_back(s->id(), std::move(data));
    }
  }
  return FormatMapPoseGraphs(map_id, graphs);
}

StatusOr<TrajectoryGraphDiagnostics> FleetEngine::GetGraphDiagnostics(const std::string& vehicle_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(const auto s, FindSession(vehicle_id));
  if (!s->optimizer()) {
    return FailedPrecondition("vehicle " + vehicle_id + " has no pose graph (disabled, restored or localizing without one)");
  }
  return s->optimizer()->Diagnostics();
}

void FleetEngine::BeginShutdown() { registry_.BeginShutdown(); }

void FleetEngine::AddListener(EngineListener* listener) { listeners_.Add(listener); }

void FleetEngine::RemoveListener(EngineListener* listener) { listeners_.Remove(listener); }

}  // namespace fleetslam
