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

// A node's rays (node frame) at its pose in the world frame.
struct WorldNodeRays {
  int index = 0;
  Rigid2d T_world_node;
  std::shared_ptr<const std::vector<Ray>> rays_node;
};

class VehicleMapPart {
 public:
  VehicleMapPart() = default;
  // A share that no longer changes (a trajectory restored from a saved state): the submaps and nodes stay at
  // the given world poses.
  static VehicleMapPart Frozen(const std::vector<WorldSubmap>& submaps, const std::vector<WorldNodeRays>& nodes);

  // Records the new nodes: each joins the recent ones, and a finished even submap replaces its nodes.
  void AddNodes(const std::vector<TrajectoryGraphNodeInput>& nodes);
  // Submaps finished without a node (the trajectory ended); a finished even submap replaces its nodes.
  void AddFinishedSubmaps(const std::vector<std::shared_ptr<const Submap2d>>& submaps);
  void SetSnapshot(TrajectoryGraphSnapshot snapshot) { snapshot_ = std::move(snapshot); }

  // Adds the share to `grid`; nothing before the vehicle's graph started (its rays are held back while the
  // world alignment is undecided).
  void AddTo(const RayInsertionOptions& insertion, ProbabilityGrid* grid) const;

  // The finished partition submaps and the recent nodes at their poses in the latest snapshot (empty before
  // the vehicle's graph started): what a saved state keeps, and what localisation matches against.
  std::vector<WorldSubmap> WorldSubmaps() const;
  std::vector<WorldNodeRays> WorldRecentNodes() const;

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
  Rigid2d WorldPose(const std::shared_ptr<const Submap2d>& submap) const;
  Rigid2d WorldPose(const RecentNode& node) const;

  std::vector<RecentNode> recent_;
  TrajectoryGraphSnapshot snapshot_;
};

}  // namespace fleetslam
