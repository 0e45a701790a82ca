// The engine as its callers see it: the gRPC service (server/) and `fleetslam run` call these methods, and a
// service unit test can fake them. FleetEngine (fleet_engine.h) is the implementation.
//
// Threading: every method is thread-safe. Each vehicle's messages are processed in acceptance order; the
// queries (pose, trajectory, status, maps, boundaries) never wait for a pose-graph solve or a map assembly.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/engine/engine_listener.h"
#include "core/engine/engine_options.h"
#include "core/engine/engine_state.h"
#include "core/engine/engine_types.h"
#include "core/engine/merged_view_types.h"
#include "core/engine/trajectory_builder.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/grid_raster.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

class EngineInterface {
 public:
  virtual ~EngineInterface() = default;

  virtual StatusOr<RegisterOutcome> RegisterVehicle(const VehicleDescription& vehicle,
                                                    const std::optional<GeodeticOrigin>& map_origin) = 0;
  // Every vehicle when `map_id` is empty.
  virtual std::vector<VehicleDescription> ListVehicles(const std::string& map_id) const = 0;

  // A vehicle has at most one open stream. OpenStream returns its last accepted seq (where to resume).
  virtual StatusOr<uint64_t> OpenStream(const std::string& vehicle_id) = 0;
  virtual void CloseStream(const std::string& vehicle_id) = 0;
  // Validates and queues one message; `backpressure` says how long to wait for space in a full queue.
  virtual AcceptOutcome Accept(const std::string& vehicle_id, SensorMessage message,
                               Backpressure backpressure = Backpressure::kBounded) = 0;
  // Counts a message rejected before it reached Accept (e.g. malformed on the wire) in the vehicle's status.
  virtual void CountRejected(const std::string& vehicle_id) = 0;
  virtual StatusOr<SessionCounters> GetCounters(const std::string& vehicle_id) const = 0;
  // Waits until every message accepted before the call is processed; returns the counters then.
  virtual StatusOr<SessionCounters> WaitProcessed(const std::string& vehicle_id, std::chrono::milliseconds timeout) = 0;

  // The latest pose and the seq of the last message it reflects, read together. `optimized` (optional):
  // whether the pose is placed by the pose graph's solution (else the EKF's, corrected by local scan matching
  // and the GNSS alignment).
  virtual StatusOr<StampedPose2d> GetPose(const std::string& vehicle_id, uint64_t* last_processed_seq,
                                          bool* optimized = nullptr) const = 0;
  // `optimized` (optional) says whether the poses come from the pose graph's solution.
  virtual StatusOr<std::vector<StampedPose2d>> GetTrajectory(const std::string& vehicle_id,
                                                             bool* optimized = nullptr) const = 0;
  // The moving objects of the vehicle's latest radar cycle, in the world frame.
  virtual StatusOr<std::vector<WorldObject>> GetDynamicObjects(const std::string& vehicle_id) const = 0;
  virtual StatusOr<GridRaster> GetMap(const std::string& map_id, const std::optional<WorldRegion>& region,
                                      double resolution_m) const = 0;
  // The vehicle's live grid (seed 000 eq. 6): the window around it, at the live grid's resolution.
  virtual StatusOr<GridRaster> GetLiveMap(const std::string& vehicle_id) const = 0;
  // What the vehicles of the ego's map see around it, merged into the ego's vehicle frame at its latest stamp,
  // with forward collision warnings (merged_view.h, collision_warning.h; engine.merged_view). Reads each
  // vehicle's latest processed state; never waits for a solve. NOT_FOUND for an unknown vehicle,
  // INVALID_ARGUMENT for a radius not in (0, engine.merged_view.max_radius_m], FAILED_PRECONDITION when the ego
  // is not in its map's frame or has no pose yet.
  virtual StatusOr<MergedView> GetMergedView(const std::string& ego_vehicle_id, double radius_m) const = 0;
  // The road boundaries around the vehicle from its latest boundary frame (world frame).
  virtual StatusOr<BoundaryFrameResult> GetRoadBoundaries(const std::string& vehicle_id) const = 0;
  // A map's boundaries fused over its vehicles, in `region` (everything when nullopt).
  virtual StatusOr<std::vector<FusedBoundary>> GetMapBoundaries(const std::string& map_id,
                                                                const std::optional<WorldRegion>& region) const = 0;
  // The map's OctoMap as a `.bt` file (core/mapping/octo_map_3d.h); FAILED_PRECONDITION while it has no 3D data.
  virtual StatusOr<std::string> ExportOctoMap(const std::string& map_id) const = 0;
  virtual std::vector<VehicleStatusInfo> GetVehicleStatus() const = 0;
  virtual std::vector<MapStatusInfo> GetMapStatus() const = 0;

  // Closes the vehicle for further data and waits (up to `timeout`) until its queue is processed.
  virtual StatusOr<SessionCounters> FinishTrajectory(const std::string& vehicle_id, std::chrono::milliseconds timeout) = 0;
  // Loop-closure search and a pose-graph solve to convergence for every vehicle of the map (in vehicle-id
  // order; two rounds with engine.merge.fleet_closures and several vehicles, so that each answers the others'
  // final solutions), then the map's grid is assembled from the submaps at the solution. Waits (up to `timeout` per
  // vehicle) for what was accepted before. NOT_FOUND for an unknown map, FAILED_PRECONDITION when the pose
  // graph is disabled.
  virtual Status RunFinalOptimization(const std::string& map_id, std::chrono::milliseconds timeout) = 0;
  // The map's pose graphs in g2o text: per vehicle (id order) its trajectory nodes and submap origins,
  // numbered consecutively over the file, with a comment line naming the vehicle and its id range.
  virtual StatusOr<std::string> ExportPoseGraph(const std::string& map_id) const = 0;

  // The state as a saved file keeps it (engine_state.h). Each vehicle and map is read under its own locks, so
  // while vehicles stream each is saved as it is at the moment it is read; finish their trajectories (or stop
  // their streams) first for one consistent cut. A pose graph being solved is read when the solve ends.
  virtual EngineState CaptureState() const = 0;
  // One map and its vehicles, read as CaptureState reads them (NOT_FOUND for an unknown map): what the durable
  // store checkpoints (core/store/durable_store.h).
  virtual StatusOr<EngineState> CaptureMapState(const std::string& map_id) const = 0;
  // Adds the saved maps and vehicles (restored vehicles are finished; engine_state.h). All or nothing:
  // ALREADY_EXISTS when a saved map or vehicle id is already on this engine, FAILED_PRECONDITION when the
  // state does not fit this engine's configuration, INVALID_ARGUMENT for an inconsistent state (names the item).
  virtual Status RestoreState(EngineState state) = 0;

  // Stops accepting data (Accept answers UNAVAILABLE); queued messages are still processed.
  virtual void BeginShutdown() = 0;

  // Listeners receive events from the workers (engine_listener.h); RemoveListener returns once none is
  // being delivered to it any more.
  virtual void AddListener(EngineListener* listener) = 0;
  virtual void RemoveListener(EngineListener* listener) = 0;

  virtual int worker_threads() const = 0;
  virtual const EngineOptions& options() const = 0;
};

}  // namespace fleetslam
