// Scan-to-map matching of a vehicle's radar against its own recent map: the local SLAM step that keeps the
// EKF's odometry from drifting (issue "SLAM core"; seed 003 section 4.5 in its continuous form, Hess et al.
// 2016 section IV).
//
// Radar frames are sparse, so the static detections of `cycles_per_scan` consecutive cycles are accumulated
// into one scan, each cycle's points moved into the newest cycle's vehicle frame with the EKF's relative
// motion. The scan is matched (CeresScanMatcher on a Gaussian-smoothed copy of the matching submap around
// it, core/mapping/submap_2d.h) from the guess T_local_odom * T_odom_vehicle, and an accepted match updates
// T_local_odom, the correction that takes the EKF's odometry frame to the local SLAM frame. The scan's rays
// are then inserted into the active submaps at the corrected pose. A match is accepted when Ceres converged,
// the scan's mean probability on the submap reaches min_mean_probability and the correction stays within
// max_correction_m / max_correction_rad (a larger jump is more likely a wrong match than drift over one scan).
//
// Every scan becomes a trajectory node of the pose graph (LocalSlamNode): its local pose, the submaps it
// went into with the relative poses (the scan-match factors; with the matcher's covariance when matched),
// its points for loop closure and its rays for the map. The pose graph (trajectory_graph.h) places nodes and
// submaps in the world; local SLAM itself never sees the optimised poses.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/math.h"
#include "core/mapping/probability_grid.h"
#include "core/mapping/submap_2d.h"
#include "core/mapping/ray_insertion.h"
#include "core/scan_matching/ceres_scan_matcher.h"
#include "core/scan_matching/correlative_scan_matcher.h"
#include "core/scan_matching/scan_match_grid.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct LocalSlamOptions {
  bool enabled = true;
  int cycles_per_scan = 5;            // radar cycles accumulated into one scan (~0.3 s of a 5-radar car)
  int min_points = 40;                // fewer static points: no match (the correction is kept)
  double max_range_m = 60.0;          // farther points are inserted but not matched (azimuth error grows)
  double resolution_m = 0.2;          // of the local map
  double smoothing_sigma_m = 0.3;     // Gaussian blur for the Ceres matcher (about the radar's position noise)
  double min_mean_probability = 0.35;
  double max_correction_m = 1.0;
  double max_correction_rad = 0.05;
  int scans_per_submap = 40;          // even: each submap receives this many scans, a new one every half
  // A matched scan's insertion into the other active submap gets the match's covariance (rotated into that
  // submap's frame) times this; 0: no covariance, so the pose graph ties it with its weak unmatched-insertion
  // factor. The node's pose relative to that submap is as certain as the match (both submaps share the local
  // frame), but the scans_per_submap / 2 nodes the two submaps share all carry the same information about
  // where one submap lies relative to the other: at scale 1 the graph counts it that many times and becomes
  // too stiff for loop closures to bend (aces, seed 3: 52 of 75 closures given up by DCS, ATE 5.3 m); at 0 it
  // bends at submap switches (aces, seed 3: the largest kinks, 4-9 degrees, at nodes 40, 60, 80, 180, 240).
  double other_insertion_covariance_scale = 0.0;
  // Recovery: when the Ceres match is refused, a correlative search (Olson 2009, correlative_scan_matcher.h)
  // around the guess, +-recovery_linear_window_m and +-(recovery_angular_window_rad + the time since the last
  // accepted match x recovery_angular_window_rad_per_s, at most recovery_max_angular_window_rad): the
  // odometry's heading error grows with its gyro bias times the time, e.g. over a long stop (fhw stands 229 s
  // between two scans, and a 0.24 deg/s bias turns the guess by 54 deg). Ceres refines the search's best pose;
  // the refined match is accepted by min_mean_probability and by staying within max_correction_* of the
  // search's pose. It runs only when the rate times the time exceeds max_correction_rad (the odometry may have
  // turned further than the normal gate allows); otherwise a refused match is not the guess's fault and a wide
  // search would find wrong poses in symmetric places (intel, seeds 1 and 3: rotational RPE 0.79-0.86 deg
  // searching after every refusal, 0.69-0.72 deg with this rule). 0 rate: no recovery.
  double recovery_linear_window_m = 0.0;
  double recovery_angular_window_rad = 0.0;
  double recovery_angular_window_rad_per_s = 0.0;
  double recovery_max_angular_window_rad = kPi;
  CeresScanMatcherOptions ceres;

  bool IsValid(std::string* error) const;
};

struct LocalSlamCounters {
  uint64_t scans = 0;
  uint64_t matched = 0;
  uint64_t rejected = 0;      // by the acceptance tests
  uint64_t too_few_points = 0;
  uint64_t recovered = 0;     // refused, then matched by the recovery search (counted in matched too)
  double mean_match_probability = 0.0;  // over the accepted matches (the matcher's score)
  double min_match_probability = 0.0;   // the lowest accepted one
};

// One scan as a trajectory node.
struct LocalSlamNode {
  int index = 0;            // 0, 1, ... per trajectory
  int64_t stamp_ns = 0;     // of the scan's newest cycle
  Rigid2d T_local_node;     // corrected pose, local SLAM frame
  bool matched = false;     // an accepted scan match placed it
  // The scan match's mean probability on the submap (its score), whether accepted or not; 0 when no match ran.
  double match_probability = 0.0;
  struct Insertion {
    int submap_index = 0;
    Rigid2d T_submap_node;
    // Of T_submap_node (x_m, y_m, yaw_rad, submap frame): the matcher's for the matching submap when
    // matched; nullopt otherwise (the pose came from odometry, which the EKF factor already holds).
    std::optional<Eigen::Matrix3d> covariance;
  };
  std::vector<Insertion> insertions;
  std::shared_ptr<const std::vector<Ray>> rays_node;  // the scan's rays, node frame (for the map)
  ScanPointCloud scan_node;                           // points within max_range_m, node frame (loop closure)
  std::vector<std::shared_ptr<const Submap2d>> started;   // submaps this scan started (T_local_submap fixed)
  std::vector<std::shared_ptr<const Submap2d>> finished;  // submaps this scan finished (immutable from now)
};

class LocalSlam {
 public:
  // INVALID_ARGUMENT for invalid options.
  static StatusOr<std::unique_ptr<LocalSlam>> Create(const LocalSlamOptions& options,
                                                     const RayInsertionOptions& insertion);

  // One radar cycle: its static detections as rays in the vehicle frame (origin = the radar) and the EKF's
  // pose at the cycle time. Returns the node when the cycle completes a scan (cycles_per_scan cycles, or
  // `completes_scan`: a cycle that is a whole scan itself, such as a synthetic scan); T_local_odom() is then
  // the correction to apply to this and later poses.
  std::optional<LocalSlamNode> AddCycle(int64_t stamp_ns, const Rigid2d& T_odom_vehicle,
                                        const std::vector<Ray>& rays_vehicle, bool completes_scan = false);

  // The cycles not yet matched, as a last (shorter) scan; nullopt when there are none.
  std::optional<LocalSlamNode> Flush();
  // The trajectory ends (after Flush): the active submaps are finished, so every scan is in a finished
  // partition submap and the last submaps can be matched against.
  std::vector<std::shared_ptr<const Submap2d>> FinishSubmaps();

  const Rigid2d& T_local_odom() const { return T_local_odom_; }
  const LocalSlamCounters& counters() const { return counters_; }

 private:
  LocalSlam(const LocalSlamOptions& options, const RayInsertionOptions& insertion,
            std::unique_ptr<CeresScanMatcher> matcher);
  LocalSlamNode MatchAndInsert();
  // The recovery search (LocalSlamOptions::recovery_*) and Ceres from its best pose; nullopt when off or when
  // the search could not run.
  struct Recovery {
    Rigid2d searched;
    StatusOr<CeresMatch> refined;
  };
  std::optional<Recovery> Recover(const ProbabilityGrid& map, const ScanPointCloud& scan, const Rigid2d& guess_submap,
                                  int64_t stamp_ns) const;

  LocalSlamOptions options_;
  RayInsertionOptions insertion_;
  std::unique_ptr<CeresScanMatcher> matcher_;
  ActiveSubmaps2d submaps_;
  Rigid2d T_local_odom_;
  int next_node_index_ = 0;
  struct Cycle {
    int64_t stamp_ns;
    Rigid2d T_odom_vehicle;
    std::vector<Ray> rays_vehicle;
  };
  std::vector<Cycle> pending_;
  LocalSlamCounters counters_;
  int64_t last_matched_ns_ = 0;  // stamp of the latest accepted match (0: none yet)
};

}  // namespace fleetslam
