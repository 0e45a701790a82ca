// The fleet engine: every vehicle's session and every map, with the work queued per vehicle and run on a
// bounded thread pool. It is the whole service without the network: server/ translates gRPC calls into
// these methods, and `fleetslam run` drives it directly from a log.
//
// Threading: all public methods are thread-safe. Each vehicle's messages are processed in acceptance order by
// one worker at a time; different vehicles run in parallel. Queries copy what they return under the lock of
// the vehicle or map they read, so they always see a consistent state.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/engine/engine_options.h"
#include "core/engine/trajectory_builder.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/grid_raster.h"
#include "core/runtime/thread_pool.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

struct VehicleSession;
struct MapState;
struct EngineState;

struct RegisterOutcome {
  bool created = false;
  uint64_t last_accepted_seq = 0;
};

// What became of one message offered to Accept.
struct AcceptOutcome {
  enum class Kind {
    kAccepted,
    kDuplicate,    // seq <= last accepted: ignored (a resumed stream re-sending)
    kRejected,     // this message is bad; `status` says why; the stream goes on
    kStreamError,  // the stream must end with `status` (finished, shutting down, queue full too long)
  };
  Kind kind = Kind::kAccepted;
  Status status;
};

struct SessionCounters {
  uint64_t messages_accepted = 0;
  uint64_t messages_rejected = 0;
  uint64_t messages_processed = 0;
  uint64_t last_accepted_seq = 0;
  uint64_t last_processed_seq = 0;
};

// What became of a vehicle's point clouds in its map's OctoMap (engine.octomap).
struct PointCloudMapCounters {
  uint64_t clouds_inserted = 0;
  uint64_t clouds_waiting_for_alignment = 0;  // arrived while the world alignment was undecided: not mapped
  uint64_t points_inserted = 0;
  uint64_t points_out_of_bounds = 0;          // outside the OctoMap's cube (core/mapping/octo_map_3d.h)
};

struct VehicleStatusInfo {
  VehicleDescription vehicle;
  bool finished = false;
  bool streaming = false;
  SessionCounters counters;
  uint64_t scans_processed = 0;
  uint64_t detections_inserted = 0;
  std::size_t queue_depth = 0;
  double distance_travelled_m = 0.0;
  TrajectoryBuilderCounters builder;  // front end and EKF counts
  RoadBoundaryCounters boundaries;
  std::optional<TrajectoryGraphCounters> pose_graph;  // nullopt when the pose graph is disabled
  bool optimized = false;             // poses come from the pose graph's solution
  bool restored = false;              // restored from a saved state (finished; engine_state.h)
  PointCloudMapCounters point_cloud_map;
  std::string world_alignment;        // how the trajectory is placed in the map: AlignmentStateName()
};

struct MapStatusInfo {
  std::string map_id;
  GeodeticOrigin origin;
  double resolution_m = 0.0;
  std::size_t tiles = 0;
  std::size_t memory_bytes = 0;
  std::optional<WorldRegion> extent;
  uint64_t rebuilds = 0;               // times the grid was assembled from submaps at optimised poses
  double last_rebuild_wall_s = 0.0;
  std::size_t octomap_nodes = 0;         // 0 without 3D data (or with engine.octomap.enabled false)
  std::size_t octomap_memory_bytes = 0;
};

struct PoseEvent {
  std::string vehicle_id;
  StampedPose2d pose;
  uint64_t last_processed_seq = 0;
};
struct BoundaryEvent {
  std::string vehicle_id;
  BoundaryFrameResult frame;
};
struct MapEvent {
  std::string map_id;
  WorldRegion changed_region;
  uint64_t map_version = 0;
};

// Receives events from worker threads; implementations must return quickly and never call back into the
// engine while handling one.
class EngineListener {
 public:
  virtual ~EngineListener() = default;
  virtual void OnPose(const PoseEvent& event) = 0;
  virtual void OnMap(const MapEvent& event) = 0;
  // A road-boundary frame of a vehicle (engine.road_boundaries.frame_interval_s apart).
  virtual void OnBoundaries(const BoundaryEvent& /*event*/) {}
};

class FleetEngine {
 public:
  explicit FleetEngine(const EngineOptions& options);
  ~FleetEngine();  // processes everything accepted, then stops
  FleetEngine(const FleetEngine&) = delete;
  FleetEngine& operator=(const FleetEngine&) = delete;

  StatusOr<RegisterOutcome> RegisterVehicle(const VehicleDescription& vehicle,
                                            const std::optional<GeodeticOrigin>& map_origin);
  std::vector<VehicleDescription> ListVehicles(const std::string& map_id) const;

  // A vehicle has at most one open stream. OpenStream returns its last accepted seq (where to resume).
  StatusOr<uint64_t> OpenStream(const std::string& vehicle_id);
  void CloseStream(const std::string& vehicle_id);
  AcceptOutcome Accept(const std::string& vehicle_id, SensorMessage message);
  // Counts a message rejected before it reached Accept (e.g. malformed on the wire) in the vehicle's status.
  void CountRejected(const std::string& vehicle_id);
  StatusOr<SessionCounters> GetCounters(const std::string& vehicle_id) const;
  // Waits until every message accepted before the call is processed; returns the counters then.
  StatusOr<SessionCounters> WaitProcessed(const std::string& vehicle_id, std::chrono::milliseconds timeout);

  // `optimized` (optional): whether the pose is placed by the pose graph's solution (else the EKF's, corrected
  // by local scan matching and the GNSS alignment).
  StatusOr<StampedPose2d> GetPose(const std::string& vehicle_id, uint64_t* last_processed_seq,
                                  bool* optimized = nullptr) const;
  // `optimized` (optional) says whether the poses come from the pose graph's solution.
  StatusOr<std::vector<StampedPose2d>> GetTrajectory(const std::string& vehicle_id, bool* optimized = nullptr) const;
  // The moving objects of the vehicle's latest radar cycle, in the world frame.
  StatusOr<std::vector<WorldObject>> GetDynamicObjects(const std::string& vehicle_id) const;
  StatusOr<GridRaster> GetMap(const std::string& map_id, const std::optional<WorldRegion>& region,
                              double resolution_m) const;
  // The vehicle's live grid (seed 000 eq. 6): the window around it, at the live grid's resolution.
  StatusOr<GridRaster> GetLiveMap(const std::string& vehicle_id) const;
  // The road boundaries around the vehicle from its latest boundary frame (world frame).
  StatusOr<BoundaryFrameResult> GetRoadBoundaries(const std::string& vehicle_id) const;
  // A map's boundaries fused over its vehicles, in `region` (everything when nullopt).
  StatusOr<std::vector<FusedBoundary>> GetMapBoundaries(const std::string& map_id, const std::optional<WorldRegion>& region) const;
  // The map's OctoMap as a `.bt` file (core/mapping/octo_map_3d.h); FAILED_PRECONDITION while it has no 3D data.
  StatusOr<std::string> ExportOctoMap(const std::string& map_id) const;
  std::vector<VehicleStatusInfo> GetVehicleStatus() const;
  std::vector<MapStatusInfo> GetMapStatus() const;

  // Closes the vehicle for further data and waits (up to `timeout`) until its queue is processed.
  StatusOr<SessionCounters> FinishTrajectory(const std::string& vehicle_id, std::chrono::milliseconds timeout);

  // Loop-closure search and a pose-graph solve to convergence for every vehicle of the map (in vehicle-id
  // order), then the map's grid is assembled from the submaps at the solution. Waits (up to `timeout` per
  // vehicle) for what was accepted before. NOT_FOUND for an unknown map, FAILED_PRECONDITION when the pose
  // graph is disabled.
  Status RunFinalOptimization(const std::string& map_id, std::chrono::milliseconds timeout);
  // The map's pose graphs in g2o text: per vehicle (id order) its trajectory nodes and submap origins,
  // numbered consecutively over the file, with a comment line naming the vehicle and its id range.
  StatusOr<std::string> ExportPoseGraph(const std::string& map_id) const;

  // The state as a saved file keeps it (engine_state.h). Each vehicle and map is read under its own locks, so
  // while vehicles stream each is saved as it is at the moment it is read; finish their trajectories (or stop
  // their streams) first for one consistent cut. Cheap: finished submaps are shared, not copied.
  EngineState CaptureState() const;
  // Adds the saved maps and vehicles (restored vehicles are finished; engine_state.h). All or nothing:
  // ALREADY_EXISTS when a saved map or vehicle id is already on this engine, FAILED_PRECONDITION when the
  // state does not fit this engine's configuration (3D data with engine.octomap.enabled false, a different
  // OctoMap or grid resolution), INVALID_ARGUMENT for an inconsistent state (names the item).
  Status RestoreState(EngineState state);

  // Stops accepting data (Accept answers UNAVAILABLE); queued messages are still processed.
  void BeginShutdown();

  void AddListener(EngineListener* listener);
  void RemoveListener(EngineListener* listener);

  int worker_threads() const { return pool_.num_threads(); }
  const EngineOptions& options() const { return options_; }

 private:
  std::shared_ptr<VehicleSession> FindSession(const std::string& vehicle_id) const;
  std::shared_ptr<MapState> FindMap(const std::string& map_id) const;
  std::optional<MapEvent> InsertIntoMap(VehicleSession& s, const std::vector<Ray>& rays);
  // The live grid and the road-boundary tracker after a cycle's rays (state_mutex held).
  std::optional<BoundaryEvent> UpdateSurroundings(VehicleSession& s, const std::vector<Ray>& rays);
  // Casts a point cloud into the map's OctoMap at the vehicle's pose (takes the map's lock).
  OctoInsertCounts InsertIntoOctoMap(VehicleSession& s, const PointCloud& cloud, const Rigid2d& T_world_vehicle);
  void ProcessSome(const std::shared_ptr<VehicleSession>& session);
  // The finished submaps of the map's mapping vehicles at their solved poses, for a localisation session.
  StatusOr<std::vector<WorldSubmap>> LocalizationSubmaps(const std::string& map_id) const;
  // The map's sessions, NOT_FOUND for an unknown map, FAILED_PRECONDITION when the pose graph is disabled.
  StatusOr<std::vector<std::shared_ptr<VehicleSession>>> PoseGraphSessions(const std::string& map_id) const;
  // Hands the builder's new nodes to the vehicle's pose graph, solves when due (or fully), publishes the
  // solution to the builder and the map, and reassembles the map's grid after an incremental solve when an
  // assembly is due (after full solves the caller assembles once).
  std::optional<MapEvent> AdvanceGraph(VehicleSession& s, bool full);
  // The map's grid from every vehicle's partition submaps and recent nodes at their solved poses (map lock held).
  MapEvent RebuildGrid(MapState& m);
  void Notify(const std::optional<MapEvent>& event);

  const EngineOptions options_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<VehicleSession>> sessions_;  // guarded by mutex_
  std::map<std::string, std::shared_ptr<MapState>> maps_;            // guarded by mutex_
  bool shutting_down_ = false;                                       // guarded by mutex_

  mutable std::mutex listeners_mutex_;
  std::vector<EngineListener*> listeners_;  // guarded by listeners_mutex_

  ThreadPool pool_;  // last member: destroyed (drained) first
};

}  // namespace fleetslam
