// One vehicle's share of its map's grid when the grid is assembled from submaps at the pose graph's solution
// (issue "SLAM core": the global map from submaps at their optimised poses; fleet_engine.cc reassembles a map
// from every vehicle's share after solves and after RunFinalOptimization).
//
// The share is the vehicle's finished even-numbered submaps (they partition its scans, submap_2d.h) plus the
// nodes whose even submap is not finished yet, as rays. Placed by the vehicle's latest graph snapshot:
// solved submaps and nodes at their solved poses, newer ones through the snapshot's T_world_local.
#pragma once

#include <memory>
#include <vector>

#include "core/engine/trajectory_graph.h"
#include "core/mapping/probability_grid.h"
#include "core/mapping/ray_insertion.h"
#include "core/mapping/submap_2d.h"

namespace fleetslam {

class VehicleMapPart {
 public:
  // Records the new nodes: each joins the recent ones, and a finished even submap replaces its nodes.
  void AddNodes(const std::vector<TrajectoryGraphNodeInput>& nodes);
  void SetSnapshot(TrajectoryGraphSnapshot snapshot) { snapshot_ = std::move(snapshot); }

  // Adds the share to `grid`; nothing before the vehicle's graph started (its rays are held back while the
  // world alignment is undecided).
  void AddTo(const RayInsertionOptions& insertion, ProbabilityGrid* grid) const;

  std::size_t num_finished_submaps() const { return finished_.size(); }
  std::size_t num_recent_nodes() const { return recent_.size(); }

 private:
  struct RecentNode {
    int index = 0;
    int partition_submap = 0;  // the even submap it went into
    Rigid2d T_local_node;
    std::shared_ptr<const std::vector<Ray>> rays_node;
  };
  std::vector<std::shared_ptr<const Submap2d>> finished_;
  std::vector<RecentNode> recent_;
  TrajectoryGraphSnapshot snapshot_;
};

}  // namespace fleetslam
