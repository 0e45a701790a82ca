// The fleet engine: the whole service without the network. server/ translates gRPC calls into its methods
// (engine_interface.h) and `fleetslam run` drives it directly from a log.
//
// It wires the pieces that own the state, each behind its own lock:
// - VehicleRegistry (vehicle_registry.h): vehicles and maps by id;
// - per vehicle, a VehicleSession (vehicle_session.h): its IngestQueue (acceptance, sequence numbers,
//   acknowledgement counters), VehiclePipeline (front end, EKF, local SLAM, live grid, road boundaries) and
//   TrajectoryOptimizer (its pose graph);
// - per map, a FleetMap (fleet_map.h): grid, submap shares, fused boundaries, OctoMap;
// - ListenerSet (engine_listener.h): event delivery, outside every lock;
// - a ThreadPool on which each vehicle's queue is processed by one task at a time, vehicles in parallel.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/engine/engine_interface.h"
#include "core/engine/engine_listener.h"
#include "core/engine/engine_options.h"
#include "core/engine/vehicle_registry.h"
#include "core/engine/warning_monitor.h"
#include "core/runtime/thread_pool.h"

namespace fleetslam {

class FleetEngine final : public EngineInterface {
 public:
  // `options` must be valid (EngineOptions::IsValid): the config loader checks them, naming the key, before a
  // server or `fleetslam run` builds an engine; the pieces assume valid options.
  explicit FleetEngine(const EngineOptions& options);
  ~FleetEngine() override;  // processes everything accepted, then stops
  FleetEngine(const FleetEngine&) = delete;
  FleetEngine& operator=(const FleetEngine&) = delete;

  StatusOr<RegisterOutcome> RegisterVehicle(const VehicleDescription& vehicle,
                                            const std::optional<GeodeticOrigin>& map_origin) override;
  std::vector<VehicleDescription> ListVehicles(const std::string& map_id) const override;

  StatusOr<uint64_t> OpenStream(const std::string& vehicle_id) override;
  void CloseStream(const std::string& vehicle_id) override;
  AcceptOutcome Accept(const std::string& vehicle_id, SensorMessage message,
                       Backpressure backpressure = Backpressure::kBounded) override;
  void CountRejected(const std::string& vehicle_id) override;
  StatusOr<SessionCounters> GetCounters(const std::string& vehicle_id) const override;
  StatusOr<SessionCounters> WaitProcessed(const std::string& vehicle_id, std::chrono::milliseconds timeout) override;

  StatusOr<StampedPose2d> GetPose(const std::string& vehicle_id, uint64_t* last_processed_seq,
                                  bool* optimized = nullptr) const override;
  StatusOr<std::vector<StampedPose2d>> GetTrajectory(const std::string& vehicle_id,
                                                     bool* optimized = nullptr) const override;
  StatusOr<std::vector<WorldObject>> GetDynamicObjects(const std::string& vehicle_id) const override;
  StatusOr<GridRaster> GetMap(const std::string& map_id, const std::optional<WorldRegion>& region,
                              double resolution_m) const override;
  StatusOr<GridRaster> GetLiveMap(const std::string& vehicle_id) const override;
  // In fleet_engine_merged_view.cc.
  StatusOr<MergedView> GetMergedView(const std::string& ego_vehicle_id, double radius_m) const override;
  // The ego's collision warnings now, with the fleet's data and with its own radars alone, within
  // engine.merged_view.warning_radius_m (what listeners that want warnings receive; `changed` is not set).
  // NOT_FOUND for an unknown ego, FAILED_PRECONDITION as GetMergedView. In fleet_engine_merged_view.cc.
  StatusOr<WarningEvent> AssessWarnings(const std::string& ego_vehicle_id) const;
  StatusOr<BoundaryFrameResult> GetRoadBoundaries(const std::string& vehicle_id) const override;
  StatusOr<std::vector<FusedBoundary>> GetMapBoundaries(const std::string& map_id,
                                                        const std::optional<WorldRegion>& region) const override;
  StatusOr<std::string> ExportOctoMap(const std::string& map_id) const override;
  std::vector<VehicleStatusInfo> GetVehicleStatus() const override;
  std::vector<MapStatusInfo> GetMapStatus() const override;

  StatusOr<SessionCounters> FinishTrajectory(const std::string& vehicle_id, std::chrono::milliseconds timeout) override;
  Status RunFinalOptimization(const std::string& map_id, std::chrono::milliseconds timeout) override;
  StatusOr<std::string> ExportPoseGraph(const std::string& map_id) const override;
  // A vehicle's pose graph for pictures and diagnostics (fleetslam run --debug-dir; not part of the API).
  // NOT_FOUND for an unknown vehicle, FAILED_PRECONDITION when it has no pose graph (disabled or restored).
  StatusOr<TrajectoryGraphDiagnostics> GetGraphDiagnostics(const std::string& vehicle_id) const;

  EngineState CaptureState() const override;
  StatusOr<EngineState> CaptureMapState(const std::string& map_id) const override;
  Status RestoreState(EngineState state) override;

  void BeginShutdown() override;
  void AddListener(EngineListener* listener) override;
  void RemoveListener(EngineListener* listener) override;

  int worker_threads() const override { return pool_.num_threads(); }
  const EngineOptions& options() const override { return options_; }

 private:
  StatusOr<std::shared_ptr<VehicleSession>> FindSession(const std::string& vehicle_id) const;
  StatusOr<std::shared_ptr<FleetMap>> FindMap(const std::string& map_id) const;
  // One worker task: up to max_batch_per_task messages of the vehicle's queue, then yields to other vehicles.
  void ProcessSome(const std::shared_ptr<VehicleSession>& session);
  // Adds the session's warnings to a step's events when they are due and a listener wants them.
  void AddWarnings(const VehicleSession& session, EngineEvents* events) const;
  // The finished submaps of the map's mapping vehicles at their solved poses, for a localisation session.
  StatusOr<std::vector<WorldSubmap>> LocalizationSubmaps(const std::string& map_id) const;
  // The map's sessions, NOT_FOUND for an unknown map, FAILED_PRECONDITION when the pose graph is disabled.
  StatusOr<std::vector<std::shared_ptr<VehicleSession>>> PoseGraphSessions(const std::string& map_id) const;
  bool pose_graph_enabled() const;
  // CaptureState of every map (`only_map_id` empty) or of one.
  EngineState Capture(const std::string& only_map_id) const;

  const EngineOptions options_;
  VehicleRegistry registry_;
  ListenerSet listeners_;
  mutable WarningMonitor warning_monitor_;
  ThreadPool pool_;  // last member: destroyed (drained) first
};

}  // namespace fleetslam
