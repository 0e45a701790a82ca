// Internal state of one vehicle and one map inside the FleetEngine (not part of the engine's interface).
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "core/boundaries/boundary_map.h"
#include "core/boundaries/road_boundary_tracker.h"
#include "core/engine/engine_state.h"
#include "core/engine/fleet_engine.h"
#include "core/engine/map_assembly.h"
#include "core/engine/trajectory_builder.h"
#include "core/engine/trajectory_graph.h"
#include "core/mapping/live_grid.h"
#include "core/mapping/octo_map_3d.h"
#include "core/mapping/probability_grid.h"
#include "core/mapping/submap_2d.h"

namespace fleetslam {

struct MapState {
  MapState(std::string id, const GeodeticOrigin& o, const ProbabilityGridOptions& grid_options,
           const BoundaryMapOptions& boundary_options)
      : map_id(std::move(id)), origin(o), grid(grid_options), boundaries(boundary_options) {}

  const std::string map_id;
  const GeodeticOrigin origin;
  mutable std::shared_mutex mutex;  // readers: queries; writer: insertion
  ProbabilityGrid grid;             // guarded by mutex
  // A restored grid that cannot be reassembled from submaps (saved with the pose graph disabled): assembly
  // starts from it. Set once at restore.
  std::optional<ProbabilityGrid> base_grid;
  uint64_t version = 0;             // guarded by mutex
  BoundaryMap boundaries;           // guarded by mutex
  std::map<std::string, VehicleMapPart> parts;  // by vehicle id (sorted: assembly is deterministic); guarded by mutex
  uint64_t rebuilds = 0;                        // guarded by mutex
  double last_rebuild_wall_s = 0.0;             // guarded by mutex
  std::chrono::steady_clock::time_point last_rebuild_end;  // guarded by mutex
  std::unique_ptr<OctoMap3d> octomap;  // guarded by mutex; null when engine.octomap.enabled is false
};

struct VehicleSession {
  VehicleSession(const VehicleDescription& v, std::shared_ptr<MapState> m, TrajectoryBuilder b,
                 const LiveGridOptions& live_options, const RoadBoundaryOptions& boundary_options)
      : vehicle(v), map(std::move(m)), builder(std::move(b)), live_grid(live_options), boundary_tracker(boundary_options) {}

  const VehicleDescription vehicle;
  const std::shared_ptr<MapState> map;
  // Localisation-only (SessionMode::kLocalization): the vehicle's data never changes its map.
  bool localization() const { return vehicle.mode == SessionMode::kLocalization; }
  // A trajectory restored from a saved state: what its queries answer; it takes no data. Set once at
  // restore, before the session is shared; read without a lock.
  std::optional<TrajectoryRecord> restored;

  // Queue side: acceptance, ordering checks and counters.
  mutable std::mutex mutex;
  std::condition_variable queue_cv;      // space freed / message processed
  std::deque<SensorMessage> queue;       // guarded by mutex
  bool scheduled = false;                // a worker task owns the queue; guarded by mutex
  bool finished = false;                 // guarded by mutex
  bool streaming = false;                // guarded by mutex
  SessionCounters counters;              // guarded by mutex
  std::map<std::string, int64_t> last_stamp_ns_by_sensor;  // guarded by mutex

  // Processing side: touched only by the worker that owns the queue, and read by queries.
  mutable std::mutex state_mutex;
  TrajectoryBuilder builder;             // guarded by state_mutex
  LiveGrid live_grid;                    // guarded by state_mutex
  RoadBoundaryTracker boundary_tracker;  // guarded by state_mutex
  std::optional<BoundaryFrameResult> latest_boundaries;  // guarded by state_mutex

  // The pose graph: solved by the worker that owns the queue without holding state_mutex, so queries read
  // the builder's previous snapshot meanwhile. Lock order: graph_mutex, then state_mutex, then the map's.
  mutable std::mutex graph_mutex;
  std::unique_ptr<TrajectoryGraph> graph;  // guarded by graph_mutex; null when disabled
  int64_t last_rebuild_stamp_ns = 0;       // guarded by graph_mutex: newest node stamp at the last map rebuild
  PointCloudMapCounters point_cloud_map;                 // guarded by state_mutex
};

}  // namespace fleetslam
