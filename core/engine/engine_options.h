// Options of the FleetEngine: the server's config file (config/server.yaml, section `engine`) fills them;
// the defaults here are the documented defaults.
#pragma once

#include <cstddef>

#include "core/boundaries/boundary_map.h"
#include "core/boundaries/road_boundary_tracker.h"
#include "core/engine/merged_view.h"
#include "core/engine/trajectory_builder.h"
#include "core/engine/trajectory_graph.h"
#include "core/geo/local_enu.h"
#include "core/mapping/grid_raster.h"
#include "core/mapping/live_grid.h"
#include "core/mapping/octo_map_3d.h"
#include "core/mapping/probability_grid.h"
#include "core/mapping/ray_insertion.h"
#include "core/merging/map_merge_search.h"
#include "core/sensor/message_validation.h"

namespace fleetslam {

// The geodetic origin of a map's world frame (core/geo/local_enu.h converts to and from it).
using GeodeticOrigin = GeodeticPoint;

// Merging vehicles that have no frame in common with their map (section `engine.merge`; vehicle_merge.h).
struct MergeOptions {
  bool enabled = true;
  // Fleet closures: each map-frame vehicle's pose graph also searches the other map-frame vehicles' finished
  // submaps and holds a consistent match with the peer's submap constant (TrajectoryGraph::UpdatePeerSubmaps).
  // "final": only in RunFinalOptimization, each node searched once (deterministic: `run` and a server agree,
  // and a recovered server replays to the same bits); "live": also before every solve, so the vehicles correct
  // each other as they drive (the result then depends on how far each vehicle has got when another solves,
  // which a server's timing decides); "off". Only with `enabled`: without merging, a vehicle without GNSS is
  // placed at its odometry frame, not the map's. A vehicle placed by GNSS takes none (its peers' constant
  // submaps would override its GNSS priors); its submaps are still the others' peers.
  std::string fleet_closures = "final";
  MapMergeSearchOptions search;

  bool live_fleet_closures() const { return enabled && fleet_closures == "live"; }
  bool final_fleet_closures() const { return enabled && fleet_closures != "off"; }
  bool IsValid(std::string* error) const {
    if (fleet_closures != "off" && fleet_closures != "final" && fleet_closures != "live") {
      *error = "fleet_closures: \"" + fleet_closures + "\" is not one of off, final, live";
      return false;
    }
    return search.IsValid(error);
  }
};

struct EngineOptions {
  int worker_threads = 2;                         // vehicles processed in parallel
  std::size_t queue_capacity_per_vehicle = 2048;  // accepted but unprocessed messages per vehicle
  int enqueue_timeout_ms = 10000;                 // how long Accept waits for queue space
  int max_batch_per_task = 64;                    // messages one worker task processes before yielding
  MessageLimits limits;
  // Registration limits (engine.limits.max_vehicles, max_maps): a registration beyond them answers
  // RESOURCE_EXHAUSTED naming the key. Vehicles and maps restored from a saved state are not refused.
  std::size_t max_vehicles = 10000;
  std::size_t max_maps = 1000;
  ProbabilityGridOptions grid;
  RayInsertionOptions insertion;
  RasterLimits raster;
  TrajectoryBuilderOptions trajectory;           // radar front end, EKF, cycle grouping (section `engine.frontend`, `engine.ekf`)
  GeodeticOrigin default_origin;                  // world-frame origin of maps created without one
  LiveGridOptions live_grid;                      // each vehicle's live grid (section `engine.live_grid`)
  bool road_boundaries_enabled = true;            // section `engine.road_boundaries`
  RoadBoundaryOptions road_boundaries;
  BoundaryMapOptions boundary_map;
  TrajectoryGraphOptions pose_graph;              // each vehicle's pose graph (section `engine.pose_graph`)
  bool octomap_enabled = true;                    // section `engine.octomap`: point clouds into each map's OctoMap
  OctoMap3dOptions octomap;
  MergeOptions merge;                             // section `engine.merge`
  MergedViewOptions merged_view;                  // section `engine.merged_view` (GetMergedView)

  // Every option in its valid range. The error names the option by its key in config/server.yaml below
  // `engine` ("road_boundaries.challenge_after_m: must be > 0, got -1"); options the file does not hold, by
  // their path in these structs below the section's name.
  bool IsValid(std::string* error) const;
};

}  // namespace fleetslam
