// One vehicle's pose graph (issue "SLAM core", pose graph; Hess et al. 2016 section V, Olson 2009 for the
// correlative search): trajectory nodes (local_slam.h, one per scan) and submap origins as SE(2) poses in
// the map's world frame, solved with Ceres on SuiteSparse (core/optimization/pose_graph_2d.h).
//
// Factors:
// - EKF relative motion between consecutive nodes, with the filter's covariance (CtraEkf::RelativeMotion);
// - scan match, submap -> node, for every submap a node was inserted into: the matcher's covariance when the
//   scan was matched, a weak one (unmatched_insertion_sigma_*) otherwise, which only ties the submap to its
//   nodes (the node's pose then came from odometry, which the EKF factor already holds);
// - GNSS position priors of the antenna at the node, with a robust loss (the fixes are not fused in the EKF,
//   so they are counted once);
// - loop closures, submap -> node, from branch-and-bound search against finished submaps near the node
//   (core/scan_matching/loop_closure.h), kept only when geometrically consistent with other closures to the
//   same submap, with a robust loss.
//
// Incremental: every optimize_every_n_nodes nodes, OptimizeIfDue() searches loop closures for the nodes added
// since the previous search and runs PoseGraph2d::OptimizeIncremental (warm start, a few iterations: the
// cost of one optimisation grows like the graph). OptimizeFull() runs to convergence (RunFinalOptimization).
//
// Localisation (SessionMode::kLocalization): AddPriorSubmaps gives the graph a map's finished submaps at their
// world poses. Nodes are matched against them as against the trajectory's own finished submaps (same search,
// gates and consistency check); an accepted match enters the graph with the map's submap held constant, so
// the map places the trajectory and is never moved by it.
//
// Fleet closures (the vehicles of one map constrain each other; docs/fleet.md): UpdatePeerSubmaps gives the
// graph the other vehicles' finished submaps at their owners' latest solution. Nodes are matched against them
// as against a localisation map's (same search, gates and consistency check); an accepted match enters the graph
// with the peer's submap held constant at its owner's pose, which the next update moves. Each vehicle's solve
// thus stays the size of its own graph, while the vehicles pull each other into agreement (block coordinate
// descent over the fleet's graph: every vehicle solves its block with the others' held).
//
// World frame: nodes are buffered in the local SLAM frame until Start(T_world_local) (the GNSS alignment is
// decided, gnss_alignment.h); from then on the graph holds them at T_world_local * T_local_node initially.
//
// Not thread-safe; the vehicle's worker owns it. Snapshot() copies the solution for queries.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/status.h"
#include "core/engine/local_slam.h"
#include "core/engine/trajectory_graph_types.h"
#include "core/mapping/submap_2d.h"
#include "core/optimization/pose_graph_data.h"
#include "core/scan_matching/loop_closure.h"

namespace fleetslam {

class PoseGraph2d;  // core/optimization/pose_graph_2d.h (Ceres), kept out of this header

class TrajectoryGraph {
 public:
  // INVALID_ARGUMENT for invalid options.
  static StatusOr<std::unique_ptr<TrajectoryGraph>> Create(const TrajectoryGraphOptions& options);
  ~TrajectoryGraph();
  TrajectoryGraph(const TrajectoryGraph&) = delete;
  TrajectoryGraph& operator=(const TrajectoryGraph&) = delete;

  void AddNode(TrajectoryGraphNodeInput input);
  // Submaps finished without a node (the trajectory ended: LocalSlam::FinishSubmaps).
  void AddFinishedSubmaps(const std::vector<std::shared_ptr<const Submap2d>>& submaps);
  // Localisation: the map's finished submaps, at fixed world poses (see the header comment).
  void AddPriorSubmaps(const std::vector<WorldSubmap>& submaps);
  std::size_t num_prior_submaps() const { return prior_submaps_.size(); }
  // Fleet: the other vehicles' finished submaps (peers) where their owners' latest solution puts them, in this
  // graph's world frame (see the header comment). New ones are added; a known one (same vehicle and index) moves
  // to its new pose.
  void UpdatePeerSubmaps(const std::vector<VehicleSubmap>& peers);
  // Places the buffered nodes in the world frame and starts optimising. Later calls are ignored.
  Status Start(const Rigid2d& T_world_local);
  bool started() const { return started_; }

  // Whether OptimizeIfDue would solve now: optimize_every_n_nodes nodes arrived since the last solve.
  bool SolveDue() const;
  // Loop-closure search and an incremental solve when SolveDue(). Returns true when it solved (Snapshot()
  // changed).
  StatusOr<bool> OptimizeIfDue();
  // Loop-closure search for every node not yet searched, then a solve to convergence.
  Status OptimizeFull();

  TrajectoryGraphSnapshot Snapshot() const;
  // Nodes and submaps with their relative-pose factors (g2o export; submap ids are kSubmapIdOffset + index).
  PoseGraphData ToPoseGraphData() const;
  const TrajectoryGraphCounters& counters() const { return counters_; }
  // Every loop closure (and localisation match) in the graph, in the order added, with its weight at the
  // latest solve.
  const std::vector<LoopClosureRecord>& loop_closures() const { return closures_; }
  TrajectoryGraphDiagnostics Diagnostics() const;

  static constexpr PoseGraphNodeId kSubmapIdOffset = 1000000000;
  // + position among the map's (AddPriorSubmaps) and the peers' (UpdatePeerSubmaps) submaps, in arrival order.
  static constexpr PoseGraphNodeId kPriorSubmapIdOffset = 2000000000;

 private:
  TrajectoryGraph(const TrajectoryGraphOptions& options, std::unique_ptr<PoseGraph2d> graph);
  Status AddToGraph(const TrajectoryGraphNodeInput& input);
  void RecordFinished(const std::shared_ptr<const Submap2d>& submap);
  Status SearchLoopClosures();
  // Own submaps and the map's (prior) submaps by graph id.
  const Submap2d& SubmapOf(PoseGraphNodeId id) const;
  const LoopClosureMatcher* MatcherFor(PoseGraphNodeId submap_id);
  Rigid2d WorldPoseOfNode(int index) const;
  Rigid2d WorldPoseOfSubmap(PoseGraphNodeId submap_id) const;
  // The nearest finished submaps to search for a node: own ones (not the recent ones) and the map's.
  // `extra_radius_m`: the search window's growth beyond the base window (SearchWindow).
  // `own_and_map`: the trajectory's own and a localisation map's submaps; `peers`: the other vehicles'.
  std::vector<PoseGraphNodeId> SearchCandidates(const LocalSlamNode& node, const Rigid2d& T_world_node,
                                                double extra_radius_m, bool own_and_map, bool peers) const;
  // The branch-and-bound window for a node: the base window grown with the path since the last closure.
  LoopClosureMatcher::Window SearchWindow(int node_index) const;
  Status Solve(bool full);

  struct SubmapEntry {
    std::shared_ptr<const Submap2d> submap;
    Eigen::Vector2d center_submap_m = Eigen::Vector2d::Zero();  // of its known area (finished submaps)
    Eigen::Vector2d min_submap_m = Eigen::Vector2d::Zero();     // its known area's bounding box
    Eigen::Vector2d max_submap_m = Eigen::Vector2d::Zero();
  };
  struct PriorSubmap {
    WorldSubmap world;
    // Its known area (allocated tiles) in the submap frame: a node inside it is searched.
    Eigen::Vector2d min_submap_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d max_submap_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d center_submap_m = Eigen::Vector2d::Zero();
    bool in_graph = false;  // added (held constant) with its first accepted match
    std::string peer_vehicle_id;  // a peer's submap (UpdatePeerSubmaps); empty for a localisation map's
  };
  bool IsPeerSubmap(PoseGraphNodeId id) const;
  struct PendingClosure {
    int node_index = 0;
    LoopClosure closure;
    Rigid2d T_world_node_at_search;
    double window_m = 0.0;
  };

  TrajectoryGraphOptions options_;
  std::unique_ptr<PoseGraph2d> graph_;
  bool started_ = false;
  Rigid2d T_world_local_;  // at Start, then after each solve from the newest solved node
  std::vector<TrajectoryGraphNodeInput> nodes_;  // by index; the scans are kept for loop-closure search
  std::vector<double> path_m_;                   // by node index: path length from the first node (local poses)
  double last_closure_path_m_ = 0.0;             // path_m_ of the newest node with a closure to its own submaps
  std::vector<LoopClosureRecord> closures_;      // in the order added (= the graph's loop-closure factors)
  std::map<int, SubmapEntry> submaps_;            // every submap seen
  std::vector<PriorSubmap> prior_submaps_;        // localisation: the map's; fleet: the peers'
  std::map<std::pair<std::string, int>, std::size_t> peer_positions_;  // (vehicle, submap index) -> prior_submaps_
  std::size_t nodes_in_graph_ = 0;
  std::size_t nodes_searched_ = 0;
  std::size_t nodes_peer_searched_ = 0;  // against the peers' submaps; stays 0 until there are any
  std::size_t nodes_at_last_solve_ = 0;
  std::map<PoseGraphNodeId, std::vector<PendingClosure>> pending_closures_;  // by submap id, not yet consistent
  std::list<std::pair<PoseGraphNodeId, std::unique_ptr<LoopClosureMatcher>>> matchers_;  // most recently used first
  std::map<PoseGraphNodeId, Rigid2d> solution_;
  TrajectoryGraphCounters counters_;
};

}  // namespace fleetslam
