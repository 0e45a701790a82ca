// The values the engine's interface (engine_interface.h) takes and returns: outcomes of registration and
// acceptance, and the status of vehicles and maps. Plain structs; the counters' meanings are documented
// where they are counted (trajectory_builder.h, trajectory_graph_types.h, road_boundary_tracker.h) and in
// the API (proto/fleetslam/v1/service.proto), which carries every one of them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/boundaries/road_boundary_tracker.h"
#include "core/engine/engine_options.h"
#include "core/engine/trajectory_builder.h"
#include "core/engine/trajectory_graph_types.h"
#include "core/mapping/grid_raster.h"
#include "core/sensor/rig.h"

namespace fleetslam {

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
    kQueueFull,    // Backpressure::kNone only: the vehicle's queue is full, nothing was taken; offer it again
  };
  Kind kind = Kind::kAccepted;
  Status status;
};

// How Accept waits for space in a vehicle's full queue.
enum class Backpressure {
  // Up to engine.enqueue_timeout_ms, then kStreamError RESOURCE_EXHAUSTED: a streaming client resumes from
  // its last acknowledged seq, and one slow vehicle cannot hold a stream forever.
  kBounded,
  // Until there is space: an offline reader (`fleetslam run`), which has no client to resume, waits for the
  // pipeline instead of failing.
  kWait,
  // Not at all: kQueueFull at once (RESOURCE_EXHAUSTED saying the queue is full), nothing taken or counted.
  // The server's streams, which must not block a gRPC thread, offer the message again later
  // (server/stream_waiter.h) and end the stream after engine.enqueue_timeout_ms, as kBounded would.
  kNone,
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

// How a vehicle's trajectory is placed in its map's frame (vehicle_merge.h, docs/fleet.md).
struct MergeStatusInfo {
  // "pending": the world alignment (or the map root's) is undecided; "map": in the map frame; "own": in its
  // own frame, not yet merged (its share is held out of the map).
  std::string frame = "pending";
  // How it came into the map frame: "root" (the map's first vehicle), "gnss", "odometry" (merging disabled:
  // the odometry frame is taken as the map's), "place_recognition", "saved" (restored). Empty until then.
  std::string method;
  std::optional<double> merged_at_data_s;  // from the vehicle's first pose-graph node to its joining the map frame
  Rigid2d T_map_frame;                     // the vehicle's own frame in the map frame (identity unless merged)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of T_map_frame [x_m, y_m, yaw_rad]; 0 unless merged
  uint64_t attempts = 0;    // merge attempts (one per finished submap while in its own frame)
  uint64_t candidates = 0;  // attempts whose best match passed every gate (hypotheses)
  double total_attempt_ms = 0.0;
  double max_attempt_ms = 0.0;
  std::string last_rejection;  // why the latest attempt found no candidate
  // The deciding match (place recognition): the other vehicle, its score, and the frame each stage implied
  // (seed 001 Table 1: the global search's q0, ICP, CSM = T_map_frame).
  std::string matched_vehicle_id;
  double search_score = 0.0;
  double icp_inlier_fraction = 0.0;
  Rigid2d T_map_frame_search;
  Rigid2d T_map_frame_icp;
  std::size_t agreeing_matches = 0;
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
  LocalSlamCounters local_slam;       // scan-to-submap matching (all 0 when local SLAM is off)
  RoadBoundaryCounters boundaries;
  std::optional<TrajectoryGraphCounters> pose_graph;  // nullopt when the pose graph is disabled
  bool optimized = false;             // poses come from the pose graph's solution
  bool restored = false;              // restored from a saved state (finished; engine_state.h)
  PointCloudMapCounters point_cloud_map;
  std::string world_alignment;        // how the trajectory is placed in the map: AlignmentStateName()
  MergeStatusInfo merge;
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

}  // namespace fleetslam
