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
#include <vector>

#include "core/common/status.h"
#include "core/ekf/ctra_ekf.h"
#include "core/engine/local_slam.h"
#include "core/mapping/submap_2d.h"
#include "core/optimization/pose_graph_2d.h"
#include "core/scan_matching/loop_closure.h"

namespace fleetslam {

struct TrajectoryGraphOptions {
  bool enabled = true;
  int optimize_every_n_nodes = 20;
  // The map's grid is reassembled from submaps after a solve at most this often (data time; always after a
  // full solve): one assembly costs about as much as inserting every submap once.
  double map_rebuild_interval_s = 10.0;
  // ... and only when the time since the last assembly is at least its duration / this fraction (wall clock),
  // so assembling a large map takes at most about this share of a worker. The final assembly after
  // RunFinalOptimization always runs, so results do not depend on it.
  double map_rebuild_max_busy_fraction = 0.1;
  PoseGraphSolverOptions solver;
  // Floors on the EKF relative-motion standard deviations (the filter can be over-confident over 0.3 s).
  double min_odometry_sigma_m = 0.01;
  double min_odometry_sigma_rad = 0.002;
  // When the EKF cannot answer (a gap beyond its history): the local poses' difference with these sigmas.
  double fallback_odometry_sigma_m = 1.0;
  double fallback_odometry_sigma_rad = 0.1;
  double min_scan_match_sigma_m = 0.02;
  double min_scan_match_sigma_rad = 0.002;
  // Localisation: floors on a match to the map's submaps. The map's submaps carry their own placement error
  // (their trajectory's), so a match to the map is trusted less than one within the trajectory; measured on
  // demo-loop (docs/localization.md), 0.02 m / 0.002 rad raised RPE from 0.061 to 0.085 m, 0.1 m / 0.01 rad
  // did not.
  double min_map_match_sigma_m = 0.1;
  double min_map_match_sigma_rad = 0.01;
  double unmatched_insertion_sigma_m = 1.0;
  double unmatched_insertion_sigma_rad = 0.1;
  bool gnss_priors = true;
  RobustLossOptions gnss_loss = RobustLossOptions::Huber(3.0);

  bool loop_closure = true;
  int loop_closure_every_n_nodes = 5;   // every k-th node searches (Cartographer samples too)
  int max_loop_candidates_per_node = 2; // the nearest finished submaps within the radius
  double loop_search_radius_m = 15.0;   // node to the centre of a finished submap, current estimate
  int loop_exclude_recent_submaps = 2;  // submaps this close in index to the node's own are not searched
  int max_cached_matchers = 8;          // precomputed branch-and-bound grids kept (each is several MB)
  double loop_refinement_smoothing_sigma_m = 0.3;
  // The closure's loss: Huber at 10 sigma (Cartographer's choice). A redescending loss (Cauchy) would let a
  // closure that found metres of drift pull with almost no force; consistency checking guards against wrong
  // closures instead.
  LoopClosureOptions matcher = [] {
    LoopClosureOptions o;
    o.loss = RobustLossOptions::Huber(10.0);
    return o;
  }();
  LoopClosureConsistencyOptions consistency;

  bool IsValid(std::string* error) const;
};

// What the builder knows about a node beyond local SLAM's output.
struct TrajectoryGraphNodeInput {
  LocalSlamNode node;
  // EKF relative motion from the previous node to this one (nullopt for the first node or when the filter
  // could not answer).
  std::optional<RelativeMotionEstimate> odometry;
  struct GnssPrior {
    Eigen::Vector2d p_world_antenna_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d p_node_antenna_m = Eigen::Vector2d::Zero();  // the antenna at the fix time, node frame
    double stddev_m = 1.0;
  };
  std::vector<GnssPrior> gnss;
};

struct TrajectoryGraphCounters {
  uint64_t nodes = 0;
  uint64_t submaps = 0;
  uint64_t optimizations = 0;
  uint64_t loop_searches = 0;            // node-to-submap searches run
  uint64_t loop_candidates_matched = 0;  // passed the matcher's gates
  uint64_t loop_closures_added = 0;      // consistent, in the graph
  uint64_t map_searches = 0;             // localisation: node-to-map-submap searches run
  uint64_t map_matches_added = 0;        // localisation: consistent matches to the map's submaps, in the graph
  uint64_t matchers_built = 0;           // branch-and-bound grids precomputed (cache misses of max_cached_matchers)
  uint64_t gnss_priors = 0;
  uint64_t odometry_fallbacks = 0;
  // Nodes whose pose or some factor the graph refused (non-finite values, which local SLAM and the EKF should
  // never produce): reported rather than hidden; expected to stay 0.
  uint64_t nodes_rejected = 0;       // node pairs without an EKF relative motion (local poses, loosely)
  double last_optimization_wall_s = 0.0;
  double last_loop_search_wall_s = 0.0;
};

// The solution as queries see it.
struct TrajectoryGraphSnapshot {
  bool started = false;
  std::vector<Rigid2d> T_world_node;         // by node index; the nodes in the graph at the last solve
  std::map<int, Rigid2d> T_world_submap;     // by submap index
  // For nodes newer than the last solve: T_world_local * T_local_node.
  Rigid2d T_world_local;
  uint64_t optimizations = 0;
};

class TrajectoryGraph {
 public:
  // INVALID_ARGUMENT for invalid options.
  static StatusOr<std::unique_ptr<TrajectoryGraph>> Create(const TrajectoryGraphOptions& options);

  void AddNode(TrajectoryGraphNodeInput input);
  // Submaps finished without a node (the trajectory ended: LocalSlam::FinishSubmaps).
  void AddFinishedSubmaps(const std::vector<std::shared_ptr<const Submap2d>>& submaps);
  // Localisation: the map's finished submaps, at fixed world poses (see the header comment).
  void AddPriorSubmaps(const std::vector<WorldSubmap>& submaps);
  std::size_t num_prior_submaps() const { return prior_submaps_.size(); }
  // Places the buffered nodes in the world frame and starts optimising. Later calls are ignored.
  Status Start(const Rigid2d& T_world_local);
  bool started() const { return started_; }

  // Loop-closure search and an incremental solve when optimize_every_n_nodes nodes arrived since the last one.
  // Returns true when it solved (Snapshot() changed).
  StatusOr<bool> OptimizeIfDue();
  // Loop-closure search for every node not yet searched, then a solve to convergence.
  Status OptimizeFull();

  TrajectoryGraphSnapshot Snapshot() const;
  // Nodes and submaps with their relative-pose factors (g2o export; submap ids are kSubmapIdOffset + index).
  PoseGraphData ToPoseGraphData() const;
  const TrajectoryGraphCounters& counters() const { return counters_; }

  static constexpr PoseGraphNodeId kSubmapIdOffset = 1000000000;
  static constexpr PoseGraphNodeId kPriorSubmapIdOffset = 2000000000;  // + position in AddPriorSubmaps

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
  std::vector<PoseGraphNodeId> SearchCandidates(const LocalSlamNode& node, const Rigid2d& T_world_node) const;
  Status Solve(bool full);

  struct SubmapEntry {
    std::shared_ptr<const Submap2d> submap;
    Eigen::Vector2d center_submap_m = Eigen::Vector2d::Zero();  // of its known area (finished submaps)
  };
  struct PriorSubmap {
    WorldSubmap world;
    // Its known area (allocated tiles) in the submap frame: a node inside it is searched.
    Eigen::Vector2d min_submap_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d max_submap_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d center_submap_m = Eigen::Vector2d::Zero();
    bool in_graph = false;  // added (held constant) with its first accepted match
  };
  struct PendingClosure {
    int node_index = 0;
    LoopClosure closure;
    Rigid2d T_world_node_at_search;
  };

  TrajectoryGraphOptions options_;
  std::unique_ptr<PoseGraph2d> graph_;
  bool started_ = false;
  Rigid2d T_world_local_;  // at Start, then after each solve from the newest solved node
  std::vector<TrajectoryGraphNodeInput> nodes_;  // by index; the scans are kept for loop-closure search
  std::map<int, SubmapEntry> submaps_;            // every submap seen
  std::vector<PriorSubmap> prior_submaps_;        // localisation: the map's
  std::size_t nodes_in_graph_ = 0;
  std::size_t nodes_searched_ = 0;
  std::size_t nodes_at_last_solve_ = 0;
  std::map<PoseGraphNodeId, std::vector<PendingClosure>> pending_closures_;  // by submap id, not yet consistent
  std::list<std::pair<PoseGraphNodeId, std::unique_ptr<LoopClosureMatcher>>> matchers_;  // most recently used first
  std::map<PoseGraphNodeId, Rigid2d> solution_;
  TrajectoryGraphCounters counters_;
};

}  // namespace fleetslam
