// Merging a vehicle that has no shared frame into a map (seed 001 section 4.2: Algorithm 1, eqs. 8-9), by place
// recognition: the vehicle's newest finished submap (the query, in the vehicle's own frame) is matched against
// the map's finished submaps (the targets, in the map frame) without any guess.
//
// One attempt, per target submap:
// 1. global search: branch and bound over the whole target grid at every yaw
//    (FastCorrelativeScanMatcher::MatchFullGrid) of the query's occupied cells, decimated: S of eq. 9 is the
//    correlation score, and the best pose is the "leader detection" stage's q0 when no leader is seen;
// 2. ICP (PCL, icp_2d.h) of the query's points onto the target's occupied cells from q0;
// 3. CSM: Ceres refinement on the smoothed target grid from q0 (ceres_scan_matcher.h), with its covariance;
// 4. gates: search score >= search.min_score, refined mean probability >= min_refined_probability, ICP inlier
//    share >= min_inlier_fraction, and ICP and CSM agreeing within max_icp_csm_*: two independent refinements
//    that land in different basins mean an ambiguous match.
// The best target passing every gate (highest search score) is the attempt's candidate; it implies the
// vehicle's frame in the map, T_map_frame = T_map_target * T_target_query * T_frame_query^-1.
//
// Verification across attempts: a candidate is only a hypothesis. The merge is decided once min_consistent
// candidates from query submaps that share no scan (indices at least 2 apart: consecutive submaps overlap by
// half) imply the same T_map_frame within the consistency tolerances plus the drift allowed over the path between
// them (ConsistentLoopClosures: a wrong match rarely agrees with another). Until then nothing is merged.
//
// Cost: the global search's precomputed grids are kept for up to max_cached_targets target submaps; an attempt
// searches every target it is given (the caller chooses them).
//
// Not thread-safe; one per vehicle, used by its worker.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/status.h"
#include "core/mapping/submap_2d.h"
#include "core/merging/icp_2d.h"
#include "core/scan_matching/ceres_scan_matcher.h"
#include "core/scan_matching/fast_correlative_scan_matcher.h"
#include "core/scan_matching/loop_closure.h"
#include "core/scan_matching/scan_match_grid.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct MapMergeSearchOptions {
  double min_occupied_probability = 0.6;  // cells taken as points, on both sides
  double query_voxel_m = 0.1;
  std::size_t max_query_points = 400;
  std::size_t min_query_points = 40;  // a submap with fewer occupied cells is not tried (too little structure)
  FastCorrelativeScanMatcherOptions search = [] {
    FastCorrelativeScanMatcherOptions o;
    o.branch_and_bound_depth = 6;
    o.min_score = 0.6;
    return o;
  }();
  double refinement_smoothing_sigma_m = 0.3;
  CeresScanMatcherOptions refinement;
  double min_refined_probability = 0.35;  // on the smoothed grid, whose peaks are well below 1
  Icp2dOptions icp;
  double min_inlier_fraction = 0.5;
  double max_icp_csm_translation_m = 0.3;
  double max_icp_csm_rotation_rad = 0.03;
  LoopClosureConsistencyOptions consistency = [] {
    LoopClosureConsistencyOptions o;
    o.translation_tolerance_m = 0.5;
    o.rotation_tolerance_rad = 0.03;
    o.min_consistent = 2;
    return o;
  }();
  int max_cached_targets = 48;

  bool IsValid(std::string* error) const;
};

struct MergeQuerySubmap {
  std::shared_ptr<const Submap2d> submap;
  Rigid2d T_frame_submap;  // in the vehicle's own frame (its pose graph's solution)
};

// A map-frame vehicle's finished submap; T_world_submap is in the map frame.
using MergeTargetSubmap = VehicleSubmap;

// One verified match of a query submap to a target submap, with each stage's result (seed 001 Table 1's rows).
struct MergeCandidate {
  int query_submap_index = 0;
  Rigid2d T_frame_query;
  std::string target_vehicle_id;
  int target_submap_index = 0;
  Rigid2d T_map_target;
  Rigid2d T_target_query_search;  // global branch and bound (q0)
  Rigid2d T_target_query_icp;
  Rigid2d T_target_query_csm;     // the one the merge uses
  double search_score = 0.0;
  double refined_probability = 0.0;
  double icp_inlier_fraction = 0.0;
  Rigid2d T_map_frame;                                       // implied by the CSM result
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // of T_map_frame [x_m, y_m, yaw_rad], map frame

  // T_map_frame as another stage's relative pose would imply it.
  Rigid2d ImpliedFrame(const Rigid2d& T_target_query) const {
    return T_map_target * T_target_query * T_frame_query.inverse();
  }
};

struct MergeAttempt {
  int query_submap_index = 0;
  std::size_t targets_searched = 0;
  std::size_t targets_matched = 0;        // passed the global search's score
  std::optional<MergeCandidate> candidate;  // the best one passing every gate
  std::string rejection;                    // why there is none (the gate of the best-scoring match)
  double compute_ms = 0.0;
};

struct MergeDecision {
  Rigid2d T_map_frame;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  std::vector<MergeCandidate> agreeing;  // the consistent set; the first is the one the merge uses
};

class MapMergeSearch {
 public:
  // INVALID_ARGUMENT for bad options.
  static StatusOr<std::unique_ptr<MapMergeSearch>> Create(const MapMergeSearchOptions& options);

  // Matches `query` against every target. A candidate joins the hypotheses; decision() is set once enough of
  // them agree (and then never changes). Before they are compared, every earlier hypothesis is brought to the
  // present: its target's pose from `targets`, its query submap's from `T_frame_submaps` (the vehicle's latest
  // solution, own frame), when they hold it; both graphs keep optimising between attempts, and a hypothesis
  // is a relative pose between two submaps, not a frame. INVALID_ARGUMENT for a query without a submap.
  StatusOr<MergeAttempt> Attempt(const MergeQuerySubmap& query, const std::vector<MergeTargetSubmap>& targets,
                                 const std::map<int, Rigid2d>& T_frame_submaps = {});

  const std::optional<MergeDecision>& decision() const { return decision_; }
  const std::vector<MergeCandidate>& candidates() const { return candidates_; }

 private:
  explicit MapMergeSearch(const MapMergeSearchOptions& options, std::unique_ptr<CeresScanMatcher> refinement);
  struct Target {
    std::unique_ptr<FastCorrelativeScanMatcher> search;
    ScanMatchGrid refinement_grid;
    std::vector<Eigen::Vector2d> points_m;  // occupied cells, submap frame
  };
  // The cached precomputation for a target submap (null when its grid cannot be matched).
  const Target* TargetFor(const MergeTargetSubmap& target);
  void Decide();
  // The earlier candidates at their submaps' present poses (Attempt).
  void Refresh(const std::vector<MergeTargetSubmap>& targets, const std::map<int, Rigid2d>& T_frame_submaps);

  MapMergeSearchOptions options_;
  std::unique_ptr<CeresScanMatcher> refinement_;
  // By (vehicle id, submap index), most recently used first.
  std::list<std::pair<std::pair<std::string, int>, std::unique_ptr<Target>>> targets_;
  std::vector<MergeCandidate> candidates_;
  std::optional<MergeDecision> decision_;
};

}  // namespace fleetslam
