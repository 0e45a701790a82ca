// What FleetEngine::CaptureState returns and RestoreState takes: the engine's state as a saved file holds it
// (issue "SLAM core": the state can be saved and loaded; the file format is proto/fleetslam/v1/state.proto,
// written and read by api/state_file.h).
//
// Kept: every map (geodetic origin, each vehicle's share of its grid as finished submaps and not-yet-submapped
// nodes at their solved world poses, its fused road boundaries, its OctoMap) and every vehicle (description,
// counters, trajectory, pose graph as g2o data).
// Not kept: what a trajectory needs to continue (EKF, front-end tracks, active submaps, live grid, the boundary
// tracker's Kalman state, the pose graph's factors as Ceres holds them). A restored vehicle is therefore
// finished: its share of the map stays, its queries answer as before, and new data goes in under a new
// vehicle id, mapping or localising in the restored map (SessionMode::kLocalization).
//
// Captured submaps and rays are shared with the engine, not copied: finished submaps never change.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/boundaries/boundary_map.h"
#include "core/engine/engine_types.h"
#include "core/engine/map_assembly.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/probability_grid.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

// What a restored vehicle's queries answer (GetTrajectory, GetPose, ExportPoseGraph, GetStatus).
struct TrajectoryRecord {
  std::vector<StampedPose2d> trajectory;
  bool optimized = false;  // the trajectory is the pose graph's solution
  PoseGraphData pose_graph;  // nodes, submap origins and relative-pose factors; empty without a graph
  uint64_t scans_processed = 0;
  uint64_t detections_inserted = 0;
  double distance_travelled_m = 0.0;
};

struct SavedVehicle : TrajectoryRecord {
  VehicleDescription vehicle;
  SessionCounters counters;
  bool finished = false;   // whether the trajectory had been finished before the save (restored ones always are)
  // Its share of the map's grid (map_assembly.h); empty when the pose graph is disabled (then the map's
  // grid itself is saved, SavedMap::grid).
  std::vector<WorldSubmap> submaps;
  std::vector<WorldNodeRays> recent_nodes;
};

struct SavedMap {
  std::string map_id;
  GeodeticOrigin origin;
  // The grid as it was, for maps whose vehicles have no submaps (pose graph disabled): it cannot be reassembled.
  std::optional<ProbabilityGrid> grid;
  std::vector<FusedBoundary> boundaries;
  uint64_t next_boundary_id = 1;
  std::string octomap_tree_data;  // OctoMap3d::WriteTreeData(); empty without 3D data
  double octomap_resolution_m = 0.0;
};

struct EngineState {
  std::vector<SavedMap> maps;          // by id
  std::vector<SavedVehicle> vehicles;  // by id; each in one of `maps`
};

}  // namespace fleetslam
