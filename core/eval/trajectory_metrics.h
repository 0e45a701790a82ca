// Trajectory accuracy against a reference, in the conventions of the TUM RGB-D benchmark (ATE, RPE over a
// time step) and KITTI (relative error over path segments, as drift in percent of distance).
//
// Poses are associated by time: each estimated pose is compared with the reference interpolated at its stamp
// (linear in position, shortest-arc in yaw); estimated poses outside the reference's time span are skipped.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/io/tum_trajectory.h"

namespace fleetslam {

struct TrajectoryMetrics {
  std::size_t matched_poses = 0;
  double ate_rmse_m = 0.0;           // after the SE(2) alignment below
  double ate_max_m = 0.0;
  Rigid2d T_reference_estimate;      // the least-squares alignment (Umeyama, no scale)
  // Without any alignment: the error in the reference's frame, which is what localisation in a map is judged
  // by (the estimate is meant to be in that frame already).
  double world_rmse_m = 0.0;
  double rpe_trans_m = 0.0;          // RMS relative translation error over pose pairs `rpe_delta_s` apart
  double rpe_rot_deg = 0.0;          // RMS relative rotation error over the same pairs
  std::size_t rpe_pairs = 0;
  // Mean relative translation error over `segment_m` path segments, % of length, and the rotation error per
  // 100 m over the same segments. Empty when there is no segment: the drive along the reference is shorter
  // than one segment (drift_note says so).
  std::optional<double> drift_pct;
  std::optional<double> drift_rot_deg_per_100m;
  std::size_t drift_segments = 0;
  std::string drift_note;            // why the drift is empty ("" when it is not)
  // KITTI's odometry benchmark figure: the relative translation error averaged over every segment of every
  // length of segment_lengths_m the drive allows (as KITTI's devkit: every 10th start pose), % of length, and
  // the rotation error per 100 m the same way. Comparable between a 2 km drive and a 150 m scene, where
  // drift_pct weighs only 100 m. Empty when the drive is shorter than the shortest length.
  std::optional<double> segment_drift_pct;
  std::optional<double> segment_drift_rot_deg_per_100m;
  std::size_t segment_drift_segments = 0;
  std::vector<double> segment_drift_lengths_m;  // the lengths that had segments
  double reference_length_m = 0.0;
};

struct TrajectoryMetricsOptions {
  double rpe_delta_s = 1.0;
  double segment_m = 100.0;
  std::vector<double> segment_lengths_m = {100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0};
  double max_association_gap_s = 0.5;  // no reference pose within this of a stamp: not associated
};

// INVALID_ARGUMENT if fewer than 2 poses can be associated.
StatusOr<TrajectoryMetrics> EvaluateTrajectory(const std::vector<StampedPose2d>& reference,
                                               const std::vector<StampedPose2d>& estimate,
                                               const TrajectoryMetricsOptions& options);

// Localisation in a map that has errors of its own is judged against where the map puts things, not against
// the world: for each estimated pose (truth T_true), the map's trajectory pose whose true position is nearest
// gives the map's local error E = T_map_estimate * T_map_truth^-1 there, and the localisation should have
// found E * T_true. Returns the RMS of the translation differences over the poses with a map pose within
// `max_map_distance_m` (and how many those were). INVALID_ARGUMENT when fewer than 2 poses can be compared.
struct MapRelativeError {
  double rmse_m = 0.0;
  std::size_t compared_poses = 0;
};
StatusOr<MapRelativeError> EvaluateMapRelative(const std::vector<StampedPose2d>& reference,
                                               const std::vector<StampedPose2d>& estimate,
                                               const std::vector<StampedPose2d>& map_reference,
                                               const std::vector<StampedPose2d>& map_estimate,
                                               const TrajectoryMetricsOptions& options, double max_map_distance_m = 5.0);

// SE(2) least-squares alignment of corresponding points (Umeyama 1991 without scale): T with
// sum |ref_i - T * est_i|^2 minimal.
Rigid2d AlignSe2(const std::vector<Eigen::Vector2d>& reference, const std::vector<Eigen::Vector2d>& estimate);

// Reference pose at `stamp_ns`, interpolated; nullopt outside its span or across a gap above `max_gap_s`.
std::optional<Rigid2d> InterpolatePose(const std::vector<StampedPose2d>& trajectory, int64_t stamp_ns, double max_gap_s);

}  // namespace fleetslam
