// Map-merging accuracy of a whole fleet run: how well the run put its vehicles' trajectories into one frame,
// scored against truth in one common frame (a simulator truth file, `fleetslam dataset carmen --truth`).
//
// Per vehicle v, the estimated poses are associated with the truth by stamp as `eval trajectory` does
// (trajectory_metrics.h: the truth interpolated at each estimated stamp, estimates outside its span or across
// a gap above max_association_gap_s skipped), and ONE rigid SE(2) transform A_v (estimate frame -> truth frame)
// is fitted to the associated positions (FitRigid2d, Umeyama without scale). If the run merged the vehicles
// into one map, every A_v is the same transform (the map's offset from the truth's frame, which nobody can
// know), so what is scored is how much they differ. For each pair a < b (vehicle-id order):
//   E = A_a^-1 * A_b                       (b's estimate frame in a's: identity when the two agree)
//   translation_error_m = |E(c) - c|, c the centroid of both vehicles' associated estimated positions
//                         together (E moves the points where the vehicles drove by this much, wherever the
//                         frame's origin is)
//   orientation_error_deg = |yaw(E)|
// fleet_ate_rmse_m: one rigid SE(2) fit over every vehicle's associated positions together, the RMS of the
// position residuals: the ATE of the fleet as one trajectory in one frame.
//
// Merge states come from the run (merges.json, parsed by the caller); a vehicle's state may be unknown. A pair
// is merged when both vehicles are, not merged when either is not, unknown otherwise; its merge_data_time_s is
// the later of the two merged_at_data_s (both merged and known), its merge_compute_ms the mean_attempt_ms of
// the vehicle that merged later (at equal times the larger of the two). all_merged: every vehicle known merged.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/io/tum_trajectory.h"

namespace fleetslam {

// What a run reports about one vehicle's merge into its map.
struct VehicleMergeState {
  bool merged = false;
  std::string method;                      // "root", "gnss", "place_recognition", "leader", "none"
  std::optional<double> merged_at_data_s;  // data seconds from the vehicle's first message to its merge
  int attempts = 0;
  std::optional<double> mean_attempt_ms, max_attempt_ms;
};

struct FleetMergeVehicle {
  std::string vehicle_id;
  std::vector<StampedPose2d> reference;    // truth, the common frame
  std::vector<StampedPose2d> estimate;     // the run's trajectory
  std::optional<VehicleMergeState> merge;  // empty: unknown
};

struct FleetMergeOptions {
  double max_association_gap_s = 0.5;  // as TrajectoryMetricsOptions
  std::size_t min_poses = 3;           // associated poses a vehicle needs
};

struct FleetMergeVehicleScore {
  std::string vehicle_id;
  std::size_t poses_used = 0;
  Rigid2d T_reference_estimate;  // A_v
  double ate_rmse_m = 0.0;       // after its own fit
  std::optional<VehicleMergeState> merge;
};

struct FleetMergePairScore {
  std::string vehicle_a, vehicle_b;
  std::optional<bool> merged;
  double translation_error_m = 0.0;
  double orientation_error_deg = 0.0;
  std::optional<double> merge_data_time_s;
  std::optional<double> merge_compute_ms;
};

struct FleetMergeMetrics {
  std::vector<FleetMergeVehicleScore> vehicles;  // vehicle-id order
  std::vector<FleetMergePairScore> pairs;        // a < b
  bool all_merged = false;
  double fleet_ate_rmse_m = 0.0;
  std::size_t poses_used = 0;
};

// INVALID_ARGUMENT when there is no vehicle, two have the same id, or a vehicle has fewer than
// options.min_poses associated poses (naming it).
StatusOr<FleetMergeMetrics> EvaluateFleetMerge(std::vector<FleetMergeVehicle> vehicles,
                                               const FleetMergeOptions& options = FleetMergeOptions{});

}  // namespace fleetslam
