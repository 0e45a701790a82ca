#include "core/engine/fleet_engine.h"

#include <algorithm>
#include <chrono>

#include "core/optimization/g2o_io.h"

#include "core/common/time.h"
#include "core/engine/vehicle_session.h"
#include "core/mapping/ray_insertion.h"
#include "core/sensor/message_validation.h"

namespace fleetslam {
namespace {

bool SameDescription(const VehicleDescription& a, const VehicleDescription& b) {
  if (a.vehicle_id != b.vehicle_id || a.fleet_id != b.fleet_id || a.map_id != b.map_id || a.mode != b.mode) return false;
  if (a.rig.radars.size() != b.rig.radars.size() || a.rig.point_clouds.size() != b.rig.point_clouds.size()) return false;
  if (!a.rig.gnss_antenna_vehicle_m.isApprox(b.rig.gnss_antenna_vehicle_m)) return false;
  for (std::size_t i = 0; i < a.rig.radars.size(); ++i) {
    const auto &x = a.rig.radars[i], &y = b.rig.radars[i];
    if (x.sensor_id != y.sensor_id || x.model != y.model || !x.T_vehicle_sensor.isApprox(y.T_vehicle_sensor) ||
        x.azimuth_fov_rad != y.azimuth_fov_rad || x.elevation_fov_rad != y.elevation_fov_rad ||
        x.min_range_m != y.min_range_m || x.max_range_m != y.max_range_m || x.cycle_time_s != y.cycle_time_s ||
        x.range_rms_m != y.range_rms_m || x.azimuth_rms_rad != y.azimuth_rms_rad ||
        x.range_rate_rms_mps != y.range_rate_rms_mps) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.rig.point_clouds.size(); ++i) {
    const auto &x = a.rig.point_clouds[i], &y = b.rig.point_clouds[i];
    if (x.sensor_id != y.sensor_id || !x.T_vehicle_sensor.isApprox(y.T_vehicle_sensor) ||
        x.max_range_m != y.max_range_m) {
      return false;
    }
  }
  return true;
}

// The planar pose as a 3D one: the vehicle frame's origin on the world's z = 0 plane, rotated by yaw about z.
Eigen::Isometry3d To3d(const Rigid2d& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translate(Eigen::Vector3d(T.x_m(), T.y_m(), 0.0));
  out.rotate(Eigen::AngleAxisd(T.yaw_rad(), Eigen::Vector3d::UnitZ()));
  return out;
}

WorldRegion CellsToRegion(const CellBounds& b, double res) {
  return {static_cast<double>(b.min.x) * res, static_cast<double>(b.min.y) * res,
          static_cast<double>(b.max.x + 1) * res, static_cast<double>(b.max.y + 1) * res};
}

}  // namespace

FleetEngine::FleetEngine(const EngineOptions& options) : options_(options), pool_(options.worker_threads) {}

FleetEngine::~FleetEngine() { BeginShutdown(); }

StatusOr<RegisterOutcome> FleetEngine::RegisterVehicle(const VehicleDescription& vehicle,
                                                       const std::optional<GeodeticOrigin>& map_origin) {
  FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(vehicle));
  // A localisation session takes the map's finished submaps as they are now (read before the engine's lock:
  // it takes the sessions' and the map's locks).
  std::vector<WorldSubmap> prior_submaps;
  if (vehicle.mode == SessionMode::kLocalization && !FindSession(vehicle.vehicle_id)) {
    auto prior = LocalizationSubmaps(vehicle.map_id);
    if (!prior.ok()) return prior.status().WithContext("vehicle \"" + vehicle.vehicle_id + "\"");
    prior_submaps = std::move(*prior);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (shutting_down_) return Unavailable("the server is shutting down");
  if (const auto it = sessions_.find(vehicle.vehicle_id); it != sessions_.end()) {
    if (!SameDescription(it->second->vehicle, vehicle)) {
      return AlreadyExists("vehicle \"" + vehicle.vehicle_id +
                           "\" is already registered with a different rig or map; register it under a new id");
    }
    std::lock_guard<std::mutex> session_lock(it->second->mutex);
    return RegisterOutcome{false, it->second->counters.last_accepted_seq};
  }
  const auto existing = maps_.find(vehicle.map_id);
  const GeodeticOrigin origin =
      existing != maps_.end() ? existing->second->origin : map_origin.value_or(options_.default_origin);
  auto builder = TrajectoryBuilder::Create(vehicle, options_.trajectory, origin, options_.insertion);
  if (!builder.ok()) return builder.status().WithContext("vehicle \"" + vehicle.vehicle_id + "\"");
  std::unique_ptr<TrajectoryGraph> graph;
  if (options_.pose_graph.enabled && options_.trajectory.local_slam.enabled) {
    auto created = TrajectoryGraph::Create(options_.pose_graph);
    if (!created.ok()) return created.status();
    graph = std::move(*created);
    graph->AddPriorSubmaps(prior_submaps);
  }
  auto& map = maps_[vehicle.map_id];
  if (!map) {
    map = std::make_shared<MapState>(vehicle.map_id, origin, options_.grid, options_.boundary_map);
    if (options_.octomap_enabled) map->octomap = std::make_unique<OctoMap3d>(options_.octomap);
  }
  auto session =
      std::make_shared<VehicleSession>(vehicle, map, std::move(*builder), options_.live_grid, options_.road_boundaries);
  session->graph = std::move(graph);
  sessions_[vehicle.vehicle_id] = std::move(session);
  return RegisterOutcome{true, 0};
}

std::vector<VehicleDescription> FleetEngine::ListVehicles(const std::string& map_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<VehicleDescription> out;
  for (const auto& [id, s] : sessions_) {
    if (map_id.empty() || s->vehicle.map_id == map_id) out.push_back(s->vehicle);
  }
  return out;
}

std::shared_ptr<VehicleSession> FleetEngine::FindSession(const std::string& vehicle_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(vehicle_id);
  return it == sessions_.end() ? nullptr : it->second;
}

std::shared_ptr<MapState> FleetEngine::FindMap(const std::string& map_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = maps_.find(map_id);
  return it == maps_.end() ? nullptr : it->second;
}

StatusOr<uint64_t> FleetEngine::OpenStream(const std::string& vehicle_id) {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  std::lock_guard<std::mutex> lock(s->mutex);
  if (s->finished) return FailedPrecondition("vehicle \"" + vehicle_id + "\": trajectory is finished");
  if (s->streaming) return AlreadyExists("vehicle \"" + vehicle_id + "\" already has an open Ingest stream");
  s->streaming = true;
  return s->counters.last_accepted_seq;
}

void FleetEngine::CloseStream(const std::string& vehicle_id) {
  if (auto s = FindSession(vehicle_id)) {
    std::lock_guard<std::mutex> lock(s->mutex);
    s->streaming = false;
  }
}

AcceptOutcome FleetEngine::Accept(const std::string& vehicle_id, SensorMessage message) {
  using Kind = AcceptOutcome::Kind;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shutting_down_) return {Kind::kStreamError, Unavailable("the server is shutting down")};
  }
  auto s = FindSession(vehicle_id);
  if (!s) return {Kind::kStreamError, NotFound("vehicle \"" + vehicle_id + "\" is not registered")};
  std::unique_lock<std::mutex> lock(s->mutex);
  if (s->finished) return {Kind::kStreamError, FailedPrecondition("vehicle \"" + vehicle_id + "\": trajectory is finished")};
  if (message.seq != 0 && message.seq <= s->counters.last_accepted_seq) return {Kind::kDuplicate, Status::Ok()};
  Status valid = ValidateSensorMessage(s->vehicle.rig, message, options_.limits);
  const std::string key = SensorKey(message);
  if (valid.ok()) {
    const auto it = s->last_stamp_ns_by_sensor.find(key);
    if (it != s->last_stamp_ns_by_sensor.end() && message.stamp_ns < it->second) {
      valid = InvalidArgument("stamp_ns: " + std::to_string(message.stamp_ns) + " is before the previous " + key +
                              " message's " + std::to_string(it->second) + " (time went backwards)");
    }
  }
  if (!valid.ok()) {
    ++s->counters.messages_rejected;
    return {Kind::kRejected, valid.WithContext("seq " + std::to_string(message.seq))};
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.enqueue_timeout_ms);
  while (s->queue.size() >= options_.queue_capacity_per_vehicle) {
    if (s->queue_cv.wait_until(lock, deadline) == std::cv_status::timeout &&
        s->queue.size() >= options_.queue_capacity_per_vehicle) {
      return {Kind::kStreamError,
              ResourceExhausted("vehicle \"" + vehicle_id + "\": processing queue full (" +
                                std::to_string(options_.queue_capacity_per_vehicle) + " messages) for " +
                                std::to_string(options_.enqueue_timeout_ms) +
                                " ms; resume from the last acknowledged seq")};
    }
  }
  s->last_stamp_ns_by_sensor[key] = message.stamp_ns;
  s->counters.last_accepted_seq = message.seq;
  ++s->counters.messages_accepted;
  s->queue.push_back(std::move(message));
  if (!s->scheduled) {
    s->scheduled = true;
    pool_.Schedule([this, s] { ProcessSome(s); });
  }
  return {Kind::kAccepted, Status::Ok()};
}

void FleetEngine::CountRejected(const std::string& vehicle_id) {
  if (auto s = FindSession(vehicle_id)) {
    std::lock_guard<std::mutex> lock(s->mutex);
    ++s->counters.messages_rejected;
  }
}

std::optional<MapEvent> FleetEngine::InsertIntoMap(VehicleSession& s, const std::vector<Ray>& rays) {
  if (rays.empty() || s.localization()) return std::nullopt;
  std::unique_lock<std::shared_mutex> lock(s.map->mutex);
  const auto touched = InsertRays(rays, options_.insertion, &s.map->grid);
  if (!touched) return std::nullopt;
  return MapEvent{s.map->map_id, CellsToRegion(*touched, s.map->grid.resolution_m()), ++s.map->version};
}

OctoInsertCounts FleetEngine::InsertIntoOctoMap(VehicleSession& s, const PointCloud& cloud,
                                               const Rigid2d& T_world_vehicle) {
  const PointCloudMount* mount = s.vehicle.rig.FindPointCloud(cloud.sensor_id);  // Accept validated the id
  if (mount == nullptr || !s.map->octomap) return {};
  const Eigen::Isometry3d T_world_sensor = To3d(T_world_vehicle) * mount->T_vehicle_sensor;
  std::vector<Eigen::Vector3d> points_world_m;
  points_world_m.reserve(cloud.points_m.size());
  for (const Eigen::Vector3f& p_sensor_m : cloud.points_m) points_world_m.push_back(T_world_sensor * p_sensor_m.cast<double>());
  std::unique_lock<std::shared_mutex> lock(s.map->mutex);
  return s.map->octomap->InsertPointCloud(T_world_sensor.translation(), points_world_m);
}

std::optional<BoundaryEvent> FleetEngine::UpdateSurroundings(VehicleSession& s, const std::vector<Ray>& rays) {
  if (rays.empty()) return std::nullopt;
  const std::optional<StampedPose2d> node = s.builder.LatestNode();
  if (!node) return std::nullopt;
  // The live grid and the tracker work in the continuous (unoptimised) frame of LatestNode(): a solve that
  // moves the trajectory must not smear the window. Their output is moved into the optimised world frame.
  const Rigid2d T_world_continuous = s.builder.T_world_continuous();
  const Rigid2d T_continuous_world = T_world_continuous.inverse();
  std::vector<Ray> rays_continuous = rays;
  for (Ray& r : rays_continuous) {
    r.origin_world_m = T_continuous_world * r.origin_world_m;
    r.hit_world_m = T_continuous_world * r.hit_world_m;
  }
  s.live_grid.Update(node->stamp_ns, node->T_world_vehicle.translation(), rays_continuous);
  if (!options_.road_boundaries_enabled) return std::nullopt;
  auto frame = s.boundary_tracker.AddNode(*node, s.live_grid);
  if (!frame) return std::nullopt;
  frame->T_world_vehicle = T_world_continuous * frame->T_world_vehicle;
  for (BoundaryEstimate& b : frame->boundaries) {
    for (Eigen::Vector2d& p : b.points_world) p = T_world_continuous * p;
  }
  s.latest_boundaries = *frame;
  if (!s.localization()) {
    std::unique_lock<std::shared_mutex> lock(s.map->mutex);
    s.map->boundaries.Add(s.vehicle.vehicle_id, *frame);
  }
  return BoundaryEvent{s.vehicle.vehicle_id, std::move(*frame)};
}

void FleetEngine::ProcessSome(const std::shared_ptr<VehicleSession>& s) {
  for (int n = 0; n < options_.max_batch_per_task; ++n) {
    SensorMessage message;
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      if (s->queue.empty()) break;
      message = std::move(s->queue.front());
      s->queue.pop_front();
    }
    s->queue_cv.notify_all();
    PoseEvent pose_event;
    std::vector<Ray> rays;
    std::optional<BoundaryEvent> boundary_event;
    const auto* cloud = std::get_if<PointCloud>(&message.payload);
    bool map_cloud = false;
    {
      std::lock_guard<std::mutex> lock(s->state_mutex);
      rays = s->builder.AddMessage(message);
      pose_event = {s->vehicle.vehicle_id, s->builder.CurrentPose(), message.seq};
      boundary_event = UpdateSurroundings(*s, rays);
      // Until the world alignment is decided the pose is in the odometry frame, not the map's (the builder
      // holds its radar rays back then; clouds, being large, are not kept but counted).
      if (cloud != nullptr && options_.octomap_enabled && !s->localization()) {
        map_cloud = s->builder.alignment().state() != AlignmentState::kWaiting;
        if (!map_cloud) ++s->point_cloud_map.clouds_waiting_for_alignment;
      }
    }
    const std::optional<MapEvent> map_event = InsertIntoMap(*s, rays);
    const std::optional<MapEvent> rebuild_event = AdvanceGraph(*s, /*full=*/false);
    if (map_cloud) {
      // The vehicle's pose at the cloud's stamp (the newest message): CurrentPose() after AddMessage.
      const OctoInsertCounts counts = InsertIntoOctoMap(*s, *cloud, pose_event.pose.T_world_vehicle);
      std::lock_guard<std::mutex> lock(s->state_mutex);
      ++s->point_cloud_map.clouds_inserted;
      s->point_cloud_map.points_inserted += counts.points_inserted;
      s->point_cloud_map.points_out_of_bounds += counts.points_out_of_bounds;
    }
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      s->counters.last_processed_seq = message.seq;
      ++s->counters.messages_processed;
    }
    s->queue_cv.notify_all();
    std::lock_guard<std::mutex> lock(listeners_mutex_);
    for (auto* l : listeners_) {
      l->OnPose(pose_event);
      if (map_event) l->OnMap(*map_event);
      if (rebuild_event) l->OnMap(*rebuild_event);
      if (boundary_event) l->OnBoundaries(*boundary_event);
    }
  }
  std::lock_guard<std::mutex> lock(s->mutex);
  if (s->queue.empty()) {
    s->scheduled = false;
  } else {
    pool_.Schedule([this, s] { ProcessSome(s); });  // yield to other vehicles, then continue
  }
}

std::optional<MapEvent> FleetEngine::AdvanceGraph(VehicleSession& s, bool full) {
  if (!s.graph) {  // pose graph disabled: local SLAM's nodes have no taker
    std::lock_guard<std::mutex> lock(s.state_mutex);
    s.builder.TakeGraphNodes();
    s.builder.TakeFinishedSubmaps();
    return std::nullopt;
  }
  std::lock_guard<std::mutex> graph_lock(s.graph_mutex);
  std::vector<TrajectoryGraphNodeInput> nodes;
  std::vector<std::shared_ptr<const Submap2d>> finished;
  std::optional<Rigid2d> start;
  {
    std::lock_guard<std::mutex> lock(s.state_mutex);
    nodes = s.builder.TakeGraphNodes();
    finished = s.builder.TakeFinishedSubmaps();
    start = s.builder.GraphWorldFromLocal();
  }
  if (nodes.empty() && finished.empty() && !full && (s.graph->started() || !start)) return std::nullopt;
  int64_t newest_node_ns = 0;
  for (const TrajectoryGraphNodeInput& input : nodes) newest_node_ns = std::max(newest_node_ns, input.node.stamp_ns);
  const bool was_started = s.graph->started();
  for (const TrajectoryGraphNodeInput& input : nodes) s.graph->AddNode(input);
  s.graph->AddFinishedSubmaps(finished);
  if (start && !was_started) {
    if (Status st = s.graph->Start(*start); !st.ok()) return std::nullopt;
  }
  bool solved = false;
  if (full) {
    solved = s.graph->OptimizeFull().ok() && s.graph->started();
  } else {
    const auto due = s.graph->OptimizeIfDue();
    solved = due.ok() && *due;
  }
  const TrajectoryGraphSnapshot snapshot = s.graph->Snapshot();
  if (solved) {
    std::lock_guard<std::mutex> lock(s.state_mutex);
    s.builder.SetGraphSnapshot(snapshot);
  }
  if (s.localization()) return std::nullopt;  // no share in the map
  std::unique_lock<std::shared_mutex> map_lock(s.map->mutex);
  VehicleMapPart& part = s.map->parts[s.vehicle.vehicle_id];
  part.AddNodes(nodes);
  part.AddFinishedSubmaps(finished);
  part.SetSnapshot(snapshot);
  if (!solved || full) return std::nullopt;  // after full solves RunFinalOptimization assembles once
  const int64_t newest_ns = nodes.empty() ? s.last_rebuild_stamp_ns : newest_node_ns;
  if (NanosToSeconds(newest_ns - s.last_rebuild_stamp_ns) < options_.pose_graph.map_rebuild_interval_s) {
    return std::nullopt;
  }
  const double since_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.map->last_rebuild_end).count();
  if (s.map->rebuilds > 0 && since_s * options_.pose_graph.map_rebuild_max_busy_fraction < s.map->last_rebuild_wall_s) {
    return std::nullopt;
  }
  s.last_rebuild_stamp_ns = newest_ns;
  return RebuildGrid(*s.map);
}

MapEvent FleetEngine::RebuildGrid(MapState& m) {
  const auto start = std::chrono::steady_clock::now();
  ProbabilityGrid grid = m.base_grid ? m.base_grid->Copy() : ProbabilityGrid(options_.grid);
  for (const auto& [vehicle_id, part] : m.parts) part.AddTo(options_.insertion, &grid);
  m.grid = std::move(grid);
  ++m.rebuilds;
  m.last_rebuild_end = std::chrono::steady_clock::now();
  m.last_rebuild_wall_s = std::chrono::duration<double>(m.last_rebuild_end - start).count();
  MapEvent event{m.map_id, WorldRegion{}, ++m.version};
  if (const auto b = m.grid.KnownBounds()) event.changed_region = CellsToRegion(*b, m.grid.resolution_m());
  return event;
}

void FleetEngine::Notify(const std::optional<MapEvent>& event) {
  if (!event) return;
  std::lock_guard<std::mutex> lock(listeners_mutex_);
  for (auto* l : listeners_) l->OnMap(*event);
}

StatusOr<std::vector<std::shared_ptr<VehicleSession>>> FleetEngine::PoseGraphSessions(const std::string& map_id) const {
  if (!FindMap(map_id)) return NotFound("map \"" + map_id + "\" does not exist (no vehicle registered for it)");
  if (!options_.pose_graph.enabled || !options_.trajectory.local_slam.enabled) {
    return FailedPrecondition("the pose graph is disabled (engine.pose_graph.enabled, engine.local_slam.enabled)");
  }
  std::vector<std::shared_ptr<VehicleSession>> sessions;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, s] : sessions_) {
    if (s->vehicle.map_id == map_id) sessions.push_back(s);
  }
  return sessions;
}

StatusOr<std::vector<WorldSubmap>> FleetEngine::LocalizationSubmaps(const std::string& map_id) const {
  if (!options_.pose_graph.enabled || !options_.trajectory.local_slam.enabled) {
    return FailedPrecondition("vehicle.mode: localization matches against the map's submaps and needs the pose "
                              "graph (engine.pose_graph.enabled, engine.local_slam.enabled)");
  }
  const auto m = FindMap(map_id);
  if (!m) {
    return NotFound("vehicle.map_id: map \"" + map_id + "\" does not exist; localization does not create a map "
                    "(load a saved state with LoadState, or map it first)");
  }
  // The finished mapping trajectories' submaps: a trajectory still being mapped would move under the session.
  std::vector<std::string> finished;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, s] : sessions_) {
      if (s->vehicle.map_id != map_id || s->localization()) continue;
      std::lock_guard<std::mutex> session_lock(s->mutex);
      if (s->finished) finished.push_back(id);
    }
  }
  std::vector<WorldSubmap> out;
  {
    std::shared_lock<std::shared_mutex> lock(m->mutex);
    for (const std::string& id : finished) {
      const auto part = m->parts.find(id);
      if (part == m->parts.end()) continue;
      for (WorldSubmap& w : part->second.WorldSubmaps()) out.push_back(std::move(w));
    }
  }
  if (out.empty()) {
    return FailedPrecondition("vehicle.mode: map \"" + map_id + "\" has no finished submaps to localize in (finish "
                              "a mapping vehicle's trajectory, or load a saved state)");
  }
  return out;
}

Status FleetEngine::RunFinalOptimization(const std::string& map_id, std::chrono::milliseconds timeout) {
  const auto sessions = PoseGraphSessions(map_id);
  FLEETSLAM_RETURN_IF_ERROR(sessions.status());
  for (const auto& s : *sessions) {
    FLEETSLAM_RETURN_IF_ERROR(WaitProcessed(s->vehicle.vehicle_id, timeout).status());
    AdvanceGraph(*s, /*full=*/true);
  }
  // One assembly once every vehicle's final solution is in.
  const auto m = FindMap(map_id);
  std::optional<MapEvent> event;
  {
    std::unique_lock<std::shared_mutex> lock(m->mutex);
    event = RebuildGrid(*m);
  }
  Notify(event);
  return Status::Ok();
}

StatusOr<std::string> FleetEngine::ExportPoseGraph(const std::string& map_id) const {
  const auto sessions = PoseGraphSessions(map_id);
  FLEETSLAM_RETURN_IF_ERROR(sessions.status());
  std::string out = "# fleetslam pose graph of map " + map_id + ": trajectory nodes and submap origins (VERTEX_SE2), "
                    "EKF, scan-match and loop-closure factors (EDGE_SE2); GNSS priors are not included\n";
  PoseGraphNodeId next_id = 0;
  for (const auto& s : *sessions) {
    PoseGraphData data;
    if (s->restored) {
      data = s->restored->pose_graph;
    } else {
      std::lock_guard<std::mutex> lock(s->graph_mutex);
      if (!s->graph || !s->graph->started()) continue;
      data = s->graph->ToPoseGraphData();
    }
    // Consecutive ids over the file: trajectory nodes first, then submaps, in id order.
    std::map<PoseGraphNodeId, PoseGraphNodeId> renumber;
    for (const auto& [id, pose] : data.poses_2d) renumber[id] = next_id++;
    PoseGraphData renumbered;
    for (const auto& [id, pose] : data.poses_2d) renumbered.poses_2d[renumber[id]] = pose;
    for (PoseGraphEdge2d e : data.edges_2d) {
      e.from_id = renumber[e.from_id];
      e.to_id = renumber[e.to_id];
      renumbered.edges_2d.push_back(e);
    }
    for (PoseGraphNodeId id : data.fixed_ids) renumbered.fixed_ids.insert(renumber[id]);
    std::size_t trajectory_nodes = 0;
    for (const auto& [id, pose] : data.poses_2d) trajectory_nodes += id < TrajectoryGraph::kSubmapIdOffset ? 1 : 0;
    if (!data.poses_2d.empty()) {
      const PoseGraphNodeId first = renumber.begin()->second;
      out += "# vehicle " + s->vehicle.vehicle_id + ": trajectory nodes " + std::to_string(first) + ".." +
             std::to_string(first + static_cast<PoseGraphNodeId>(trajectory_nodes) - 1) + ", submaps " +
             std::to_string(first + static_cast<PoseGraphNodeId>(trajectory_nodes)) + ".." +
             std::to_string(next_id - 1) + "\n";
    }
    out += FormatG2o(renumbered);
  }
  return out;
}

StatusOr<SessionCounters> FleetEngine::GetCounters(const std::string& vehicle_id) const {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  std::lock_guard<std::mutex> lock(s->mutex);
  return s->counters;
}

StatusOr<SessionCounters> FleetEngine::WaitProcessed(const std::string& vehicle_id, std::chrono::milliseconds timeout) {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  std::unique_lock<std::mutex> lock(s->mutex);
  const uint64_t target = s->counters.messages_accepted;
  if (!s->queue_cv.wait_for(lock, timeout, [&] { return s->counters.messages_processed >= target; })) {
    return Status(StatusCode::kDeadlineExceeded, "vehicle \"" + vehicle_id + "\": processing did not finish within " +
                                                     std::to_string(timeout.count()) + " ms");
  }
  return s->counters;
}

StatusOr<StampedPose2d> FleetEngine::GetPose(const std::string& vehicle_id, uint64_t* last_processed_seq,
                                             bool* optimized) const {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  {
    std::lock_guard<std::mutex> lock(s->mutex);
    if (s->counters.messages_processed == 0) {
      return FailedPrecondition("vehicle \"" + vehicle_id + "\" has no processed data yet");
    }
    if (last_processed_seq) *last_processed_seq = s->counters.last_processed_seq;
  }
  if (s->restored) {
    if (s->restored->trajectory.empty()) return FailedPrecondition("vehicle \"" + vehicle_id + "\" was restored without poses");
    if (optimized) *optimized = s->restored->optimized;
    return s->restored->trajectory.back();
  }
  std::lock_guard<std::mutex> lock(s->state_mutex);
  if (optimized) *optimized = s->builder.optimized();
  return s->builder.CurrentPose();
}

StatusOr<std::vector<StampedPose2d>> FleetEngine::GetTrajectory(const std::string& vehicle_id, bool* optimized) const {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  if (s->restored) {
    if (optimized) *optimized = s->restored->optimized;
    return s->restored->trajectory;
  }
  std::lock_guard<std::mutex> lock(s->state_mutex);
  if (optimized) *optimized = s->builder.optimized();
  return s->builder.trajectory();
}

StatusOr<std::vector<WorldObject>> FleetEngine::GetDynamicObjects(const std::string& vehicle_id) const {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  std::lock_guard<std::mutex> lock(s->state_mutex);
  return s->builder.objects();
}

StatusOr<GridRaster> FleetEngine::GetMap(const std::string& map_id, const std::optional<WorldRegion>& region,
                                         double resolution_m) const {
  auto m = FindMap(map_id);
  if (!m) return NotFound("map \"" + map_id + "\" does not exist (no vehicle registered for it)");
  std::shared_lock<std::shared_mutex> lock(m->mutex);
  return Rasterize(m->grid, region, resolution_m, options_.raster);
}

StatusOr<std::string> FleetEngine::ExportOctoMap(const std::string& map_id) const {
  auto m = FindMap(map_id);
  if (!m) return NotFound("map \"" + map_id + "\" does not exist (no vehicle registered for it)");
  if (!options_.octomap_enabled) return FailedPrecondition("3D mapping is disabled (engine.octomap.enabled)");
  std::shared_lock<std::shared_mutex> lock(m->mutex);
  if (m->octomap->empty()) return FailedPrecondition("map \"" + map_id + "\" has no 3D data yet (point clouds)");
  return m->octomap->WriteBinary();
}

StatusOr<GridRaster> FleetEngine::GetLiveMap(const std::string& vehicle_id) const {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  std::lock_guard<std::mutex> lock(s->state_mutex);
  if (s->live_grid.stamp_ns() == 0) return FailedPrecondition("vehicle \"" + vehicle_id + "\" has inserted no radar data into its live grid yet");
  return s->live_grid.Raster();
}

StatusOr<BoundaryFrameResult> FleetEngine::GetRoadBoundaries(const std::string& vehicle_id) const {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  if (!options_.road_boundaries_enabled) return FailedPrecondition("road-boundary detection is disabled (engine.road_boundaries.enabled)");
  std::lock_guard<std::mutex> lock(s->state_mutex);
  if (!s->latest_boundaries) {
    return FailedPrecondition("vehicle \"" + vehicle_id + "\" has no road-boundary frame yet (it needs mapped radar data in the world frame)");
  }
  return *s->latest_boundaries;
}

StatusOr<std::vector<FusedBoundary>> FleetEngine::GetMapBoundaries(const std::string& map_id, const std::optional<WorldRegion>& region) const {
  auto m = FindMap(map_id);
  if (!m) return NotFound("map \"" + map_id + "\" does not exist (no vehicle registered for it)");
  std::shared_lock<std::shared_mutex> lock(m->mutex);
  return m->boundaries.Query(region);
}

std::vector<VehicleStatusInfo> FleetEngine::GetVehicleStatus() const {
  std::vector<std::shared_ptr<VehicleSession>> sessions;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, s] : sessions_) sessions.push_back(s);
  }
  std::vector<VehicleStatusInfo> out;
  for (const auto& s : sessions) {
    VehicleStatusInfo info;
    info.vehicle = s->vehicle;
    info.restored = s->restored.has_value();
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      info.finished = s->finished;
      info.streaming = s->streaming;
      info.counters = s->counters;
      info.queue_depth = s->queue.size();
    }
    if (s->graph) {
      std::lock_guard<std::mutex> graph_lock(s->graph_mutex);
      info.pose_graph = s->graph->counters();
    }
    std::lock_guard<std::mutex> lock(s->state_mutex);
    info.builder = s->builder.counters();
    info.boundaries = s->boundary_tracker.counters();
    info.point_cloud_map = s->point_cloud_map;
    info.world_alignment = AlignmentStateName(s->builder.alignment().state());
    if (s->restored) {
      info.optimized = s->restored->optimized;
      info.scans_processed = s->restored->scans_processed;
      info.detections_inserted = s->restored->detections_inserted;
      info.distance_travelled_m = s->restored->distance_travelled_m;
    } else {
      info.optimized = s->builder.optimized();
      info.scans_processed = info.builder.scans;
      info.detections_inserted = info.builder.detections_inserted;
      info.distance_travelled_m = s->builder.distance_travelled_m();
    }
    out.push_back(std::move(info));
  }
  return out;
}

std::vector<MapStatusInfo> FleetEngine::GetMapStatus() const {
  std::vector<std::shared_ptr<MapState>> maps;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, m] : maps_) maps.push_back(m);
  }
  std::vector<MapStatusInfo> out;
  for (const auto& m : maps) {
    std::shared_lock<std::shared_mutex> lock(m->mutex);
    MapStatusInfo info{m->map_id, m->origin, m->grid.resolution_m(), m->grid.tile_count(), m->grid.MemoryBytes(), {}, 0, 0};
    if (const auto b = m->grid.KnownBounds()) info.extent = CellsToRegion(*b, m->grid.resolution_m());
    info.rebuilds = m->rebuilds;
    info.last_rebuild_wall_s = m->last_rebuild_wall_s;
    if (m->octomap) {
      info.octomap_nodes = m->octomap->node_count();
      info.octomap_memory_bytes = m->octomap->MemoryBytes();
    }
    out.push_back(std::move(info));
  }
  return out;
}

StatusOr<SessionCounters> FleetEngine::FinishTrajectory(const std::string& vehicle_id, std::chrono::milliseconds timeout) {
  auto s = FindSession(vehicle_id);
  if (!s) return NotFound("vehicle \"" + vehicle_id + "\" is not registered");
  {
    std::lock_guard<std::mutex> lock(s->mutex);
    s->finished = true;
  }
  auto counters = WaitProcessed(vehicle_id, timeout);
  if (!counters.ok()) return counters;
  // Nothing more arrives: process the radar cycle still open in the builder.
  std::vector<Ray> rays;
  {
    std::lock_guard<std::mutex> lock(s->state_mutex);
    rays = s->builder.Flush();
  }
  Notify(InsertIntoMap(*s, rays));
  Notify(AdvanceGraph(*s, /*full=*/false));
  return counters;
}

void FleetEngine::BeginShutdown() {
  std::lock_guard<std::mutex> lock(mutex_);
  shutting_down_ = true;
}

void FleetEngine::AddListener(EngineListener* listener) {
  std::lock_guard<std::mutex> lock(listeners_mutex_);
  listeners_.push_back(listener);
}

void FleetEngine::RemoveListener(EngineListener* listener) {
  std::lock_guard<std::mutex> lock(listeners_mutex_);
  listeners_.erase(std::remove(listeners_.begin(), listeners_.end(), listener), listeners_.end());
}

}  // namespace fleetslam
