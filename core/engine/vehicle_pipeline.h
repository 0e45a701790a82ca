// One vehicle's processing state: the trajectory builder (radar front end, EKF, local SLAM;
// trajectory_builder.h), its live grid (seed 000 eq. 6) and its road-boundary tracker. Run by the worker task
// that owns the vehicle's queue; queries read it too.
//
// Locking: one lock, held while one message is applied (a few milliseconds at most) and for copies, never
// across a pose-graph solve or map assembly. What status, pose and merged-view queries need is published after
// every message as an immutable VehicleView, which they read without that lock.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/boundaries/road_boundary_tracker.h"
#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/engine/engine_options.h"
#include "core/engine/engine_state.h"
#include "core/engine/engine_types.h"
#include "core/engine/merged_view_types.h"
#include "core/engine/trajectory_builder.h"
#include "core/mapping/live_grid.h"

namespace fleetslam {

// What status, pose and merged-view queries read, published after each processed message.
struct VehicleView {
  StampedPose2d pose;  // CurrentPose() after the message (and after the pose graph step it caused)
  uint64_t last_processed_seq = 0;
  bool optimized = false;
  TrajectoryBuilderCounters builder;
  LocalSlamCounters local_slam;
  RoadBoundaryCounters boundaries;
  PointCloudMapCounters point_cloud_map;
  std::string world_alignment;  // AlignmentStateName()
  double distance_travelled_m = 0.0;
  // What merged views read (merged_view.h): the motion at `pose`, the live grid's window (shared: copied once per
  // update of the grid, not per message or query), its frame, and the latest cycle's objects (world frame).
  VehicleMotion motion;
  std::shared_ptr<const LiveGridWindow> live_grid;
  Rigid2d T_world_grid;
  std::vector<WorldObject> objects;
};

// What one message produced.
struct PipelineStep {
  std::vector<Ray> rays_world;  // for the map's grid
  StampedPose2d pose;           // CurrentPose() right after the message, before any pose graph step
  std::optional<BoundaryFrameResult> boundaries;  // a new road-boundary frame (world frame)
  bool map_cloud = false;  // a point cloud to cast into the map's OctoMap (the world alignment is decided)
};

// The pose graph's input since the last call (trajectory_graph.h).
struct GraphInput {
  std::vector<TrajectoryGraphNodeInput> nodes;
  std::vector<std::shared_ptr<const Submap2d>> finished;
  std::optional<Rigid2d> T_world_local;  // where to start the graph, once the world alignment is decided
};

class VehiclePipeline {
 public:
  VehiclePipeline(const VehicleDescription& vehicle, TrajectoryBuilder builder, const EngineOptions& options);
  VehiclePipeline(const VehiclePipeline&) = delete;
  VehiclePipeline& operator=(const VehiclePipeline&) = delete;

  PipelineStep Process(const SensorMessage& message) FLEETSLAM_EXCLUDES(mu_);
  // The radar cycle still open at the end of the trajectory: its rays (world frame).
  std::vector<Ray> Flush() FLEETSLAM_EXCLUDES(mu_);
  void CountCloudInserted(const OctoInsertCounts& counts) FLEETSLAM_EXCLUDES(mu_);

  GraphInput TakeGraphInput() FLEETSLAM_EXCLUDES(mu_);
  AlignmentState alignment_state() const FLEETSLAM_EXCLUDES(mu_);
  void SetGraphSnapshot(const TrajectoryGraphSnapshot& snapshot) FLEETSLAM_EXCLUDES(mu_);

  // Publishes the view after the message `seq` was processed (or, with nullopt, refreshes it at the same seq
  // after a pose-graph step).
  void Publish(std::optional<uint64_t> seq) FLEETSLAM_EXCLUDES(mu_, view_mu_);
  // Null before the first processed message.
  std::shared_ptr<const VehicleView> view() const FLEETSLAM_EXCLUDES(view_mu_);

  std::vector<StampedPose2d> Trajectory(bool* optimized) const FLEETSLAM_EXCLUDES(mu_);
  std::vector<WorldObject> Objects() const FLEETSLAM_EXCLUDES(mu_);
  // The published pose, motion, live grid and objects, for a merged view (merged_view.h); nullopt before the
  // first processed message. Reads the view only: never waits for a message being applied.
  std::optional<VehicleSurroundings> Surroundings() const FLEETSLAM_EXCLUDES(view_mu_);
  // FAILED_PRECONDITION before the live grid has data.
  StatusOr<GridRaster> LiveRaster() const FLEETSLAM_EXCLUDES(mu_);
  std::optional<BoundaryFrameResult> LatestBoundaries() const FLEETSLAM_EXCLUDES(mu_);
  // What a saved state keeps of the trajectory (without its pose graph).
  TrajectoryRecord Record() const FLEETSLAM_EXCLUDES(mu_);

 private:
  // The live grid and the road-boundary tracker after a cycle's rays.
  std::optional<BoundaryFrameResult> UpdateSurroundings(const std::vector<Ray>& rays_world) FLEETSLAM_REQUIRES(mu_);

  const std::string vehicle_id_;
  const bool localization_;
  const bool road_boundaries_enabled_;
  const bool octomap_enabled_;

  mutable Mutex mu_ FLEETSLAM_ACQUIRED_BEFORE(view_mu_);
  TrajectoryBuilder builder_ FLEETSLAM_GUARDED_BY(mu_);
  LiveGrid live_grid_ FLEETSLAM_GUARDED_BY(mu_);
  RoadBoundaryTracker boundary_tracker_ FLEETSLAM_GUARDED_BY(mu_);
  std::optional<BoundaryFrameResult> latest_boundaries_ FLEETSLAM_GUARDED_BY(mu_);
  PointCloudMapCounters point_cloud_map_ FLEETSLAM_GUARDED_BY(mu_);
  uint64_t last_processed_seq_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  uint64_t live_grid_updates_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  uint64_t published_grid_updates_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  std::shared_ptr<const LiveGridWindow> published_grid_ FLEETSLAM_GUARDED_BY(mu_);  // the window as of those

  mutable Mutex view_mu_;
  std::shared_ptr<const VehicleView> view_ FLEETSLAM_GUARDED_BY(view_mu_);
};

}  // namespace fleetslam
