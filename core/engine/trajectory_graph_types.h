// The pose graph's options, counters and the data it exchanges with the trajectory builder and the engine
// (trajectory_graph.h has the graph itself). Free of Ceres, so that options and status headers stay light.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/duration_histogram.h"
#include "core/common/math.h"
#include "core/ekf/ctra_ekf.h"
#include "core/engine/local_slam.h"
#include "core/optimization/pose_graph_solver_options.h"
#include "core/optimization/robust_loss.h"
#include "core/scan_matching/loop_closure.h"
#include "core/transform/rigid2.h"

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
  // Standard deviations whose variances are added to a factor's covariance (not floors: a covariance of
  // sigma^2 becomes sigma^2 + added^2): the EKF relative motion's (the filter can be over-confident over 0.3 s),
  double odometry_added_sigma_m = 0.01;
  double odometry_added_sigma_rad = 0.002;
  // When the EKF cannot answer (a gap beyond its history): the local poses' difference with these sigmas.
  double fallback_odometry_sigma_m = 1.0;
  double fallback_odometry_sigma_rad = 0.1;
  // ... a scan match's and a loop closure's,
  double scan_match_added_sigma_m = 0.02;
  double scan_match_added_sigma_rad = 0.002;
  // ... and, in localisation, a match to the map's submaps. The map's submaps carry their own placement error
  // (their trajectory's), so a match to the map is trusted less than one within the trajectory; measured on
  // demo-loop (docs/localization.md), 0.02 m / 0.002 rad raised RPE from 0.061 to 0.085 m, 0.1 m / 0.01 rad
  // did not.
  double map_match_added_sigma_m = 0.1;
  double map_match_added_sigma_rad = 0.01;
  double unmatched_insertion_sigma_m = 1.0;
  double unmatched_insertion_sigma_rad = 0.1;
  bool gnss_priors = true;
  RobustLossOptions gnss_loss = RobustLossOptions::Huber(3.0);

  bool loop_closure = true;
  int loop_closure_every_n_nodes = 5;   // every k-th node searches (Cartographer samples too)
  int max_loop_candidates_per_node = 2; // the nearest finished submaps within the radius
  double loop_search_radius_m = 15.0;   // node to a finished submap's known area (bounding box), current estimate
  // The search scales with the uncertainty (issue 14): the drift that may have built up grows with the path
  // travelled since the trajectory last closed a loop, d. A node is searched in the branch-and-bound window
  // matcher.search (linear, angular) + d * (loop_window_growth_m_per_m, loop_window_growth_rad_per_m), capped
  // at max_loop_window_m / max_loop_window_rad, against the finished submaps whose known area lies within
  // loop_search_radius_m plus that linear window. 0 growth: the fixed window.
  double loop_window_growth_m_per_m = 0.0;
  double loop_window_growth_rad_per_m = 0.0;
  double max_loop_window_m = 7.0;
  double max_loop_window_rad = 30.0 * kPi / 180.0;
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
  // Wrong closures are found by the optimiser, not averaged in (dynamic covariance scaling, Agarwal et al.,
  // ICRA 2013; robust_loss.h): each solve runs first with the closures' own loss (matcher.loss, Huber: a
  // closure that found metres of drift still pulls the graph there), then again from that solution with DCS
  // at this scale (sigmas) on every closure, which all but removes a closure that disagrees with the rest of
  // the graph. 0: the first solve only.
  double loop_closure_dcs_sigma = 0.0;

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
  uint64_t loop_closures_inconsistent = 0;  // matched, but outside the largest consistent set of their submap
  // In the graph, but given a weight below 0.5 by DCS at the latest solve (loop_closure_dcs_sigma): the
  // optimiser found them inconsistent with the rest of the graph.
  uint64_t loop_closures_downweighted = 0;
  // The largest gap between where a closure put its node and the node's estimate when it was added: the
  // largest correction a closure asked for.
  double max_closure_correction_m = 0.0;
  double max_closure_correction_rad = 0.0;
  uint64_t map_searches = 0;             // localisation: node-to-map-submap searches run
  uint64_t map_matches_added = 0;        // localisation: consistent matches to the map's submaps, in the graph
  uint64_t peer_submaps = 0;             // fleet: other vehicles' finished submaps known to the graph
  uint64_t fleet_searches = 0;           // fleet: node-to-peer-submap searches run
  uint64_t fleet_closures_added = 0;     // fleet: consistent matches to peer submaps, in the graph
  uint64_t matchers_built = 0;           // branch-and-bound grids precomputed (cache misses of max_cached_matchers)
  uint64_t gnss_priors = 0;
  uint64_t odometry_fallbacks = 0;   // node pairs without an EKF relative motion (local poses, loosely)
  // Nodes whose pose or some factor the graph refused (non-finite values, which local SLAM and the EKF should
  // never produce): reported rather than hidden; expected to stay 0.
  uint64_t nodes_rejected = 0;
  double last_optimization_wall_s = 0.0;
  double last_loop_search_wall_s = 0.0;
  // Every optimisation's and loop-search round's wall time (the Prometheus histograms, docs/operations.md).
  DurationHistogram optimization_durations;
  DurationHistogram loop_search_durations;
};

// One loop closure in the graph, for diagnostics (fleetslam run --debug-dir).
struct LoopClosureRecord {
  int node_index = 0;
  int submap_index = -1;        // the trajectory's own submap; -1 for a map's or another vehicle's submap
  std::string peer_vehicle_id;  // a fleet closure: the vehicle whose submap it is (empty otherwise)
  Rigid2d T_submap_node;        // the measurement
  double search_score = 0.0;    // branch-and-bound
  double correction_m = 0.0;    // the gap to the node's estimate when added
  double correction_rad = 0.0;
  double window_m = 0.0;        // the search window it was found in
  double weight = 1.0;          // the loss' weight at the latest solve (RobustLossWeight)
};

// The graph as `fleetslam run --debug-dir` draws it: every node with its local match score, the submaps and
// the loop closures, at the latest solution.
struct TrajectoryGraphDiagnostics {
  struct Node {
    int index = 0;
    int64_t stamp_ns = 0;
    Rigid2d T_world_node;
    bool matched = false;            // local SLAM's scan match was accepted
    double match_probability = 0.0;  // its score (LocalSlamNode::match_probability)
    double path_m = 0.0;             // path length from the first node
  };
  std::vector<Node> nodes;
  struct Submap {
    int index = 0;
    Rigid2d T_world_submap;
    std::shared_ptr<const Submap2d> submap;
  };
  std::vector<Submap> submaps;  // the vehicle's own, by index
  std::vector<LoopClosureRecord> closures;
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

}  // namespace fleetslam
