// The simulator's ground truth file (JSON), written by `fleetslam sim --truth` and read by `fleetslam eval`.
// World frame, metres, radians, stamps in ns. docs/simulator.md describes every key:
//   {"scenario": "...", "seed": N, "duration_s": D,
//    "vehicles": {"<id>": {"poses": [[stamp_ns, x_m, y_m, yaw_rad], ...] (100 Hz), "gnss": bool,
//                          "length_m", "width_m", "center_offset_m"}},
//    "walls": [[ax, ay, bx, by], ...], "wall_kinds": ["building", ...],
//    "poles": [[x, y, radius_m], ...], "pole_kinds": ["light_post", ...],
//    "vegetation": [[x, y, radius_m], ...],
//    "static_occupancy": {"resolution_m", "origin_m": [x, y], "width", "height", "cells": [[ix, iy], ...]},
//    "road_boundaries": [[[x, y], ...], ...]  (physical: each edge moved out by its road's boundary setback),
//    "road_boundary_roads": [road index, ...]  (parallel to road_boundaries and carriageway_edges),
//    "carriageway_edges": [[[x, y], ...], ...]  (the edges of the drivable surface, run for run),
//    "roads": [{"name", "width_m", "closed", "centreline": [[x, y], ...]}, ...],
//    "movers": [{"kind", "length_m", "width_m", "center_offset_m",
//                "poses": [[stamp_ns, x_m, y_m, yaw_rad, speed_mps], ...] (10 Hz)}, ...],
//    "relative_poses": [{"vehicle_a", "vehicle_b", "poses": [[stamp_ns, x_m, y_m, yaw_rad], ...]}, ...]}
// Files written before road_boundary_roads / carriageway_edges existed hold the carriageway edges as
// road_boundaries; they read with those two empty.
// relative_poses are T_a_b (b's pose in a's vehicle frame) at 10 Hz for every pair of vehicles.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/eval/boundary_metrics.h"
#include "core/io/tum_trajectory.h"
#include "tools/sim/simulator.h"
#include "tools/sim/world.h"

namespace fleetslam::sim {

struct RelativePoseTrack {
  std::string vehicle_a, vehicle_b;
  std::vector<StampedPose2d> T_a_b;
};

struct Truth {
  std::string scenario;
  uint64_t seed = 0;
  double duration_s = 0.0;
  std::map<std::string, std::vector<StampedPose2d>> poses;
  std::map<std::string, bool> gnss;  // per vehicle: did it have GNSS at all
  World world;
  std::vector<Polyline> road_boundaries;            // physical boundaries (guardrail, curb, delineator line)
  std::vector<std::size_t> road_boundary_roads;     // the road of each, and of each carriageway edge
  std::vector<Polyline> carriageway_edges;          // the edge each road_boundaries line is offset from
  std::vector<Road> roads;                          // only from MakeTruth (paths); files hold road_centrelines
  std::vector<RoadCentreline> road_centrelines;     // the roads as written and read: every 2 m, width
  std::vector<MoverTrack> movers;
  std::vector<RelativePoseTrack> relative_poses;
  struct Body {
    double length_m = 0.0, width_m = 0.0, center_offset_m = 0.0;
  };
  std::map<std::string, Body> bodies;  // per vehicle: its box as other radars see it
  double occupancy_resolution_m = 0.5;

  // Points on every true surface, every `step_m`, for map scoring.
  std::vector<Eigen::Vector2d> SurfacePoints(double step_m) const;
};

// Everything the simulator knows about a run: the scenario's world and roads, and the run's motions.
Truth MakeTruth(const Scenario& scenario, const SimOutput& output, uint64_t seed);

Status WriteTruth(const std::string& path, const Truth& truth);
StatusOr<Truth> ReadTruth(const std::string& path);
// True if the file looks like a truth file (JSON object), as opposed to a TUM trajectory.
bool IsTruthFile(const std::string& path);

}  // namespace fleetslam::sim
