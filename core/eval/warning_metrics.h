// How well a run warned of forward collisions (issue 17, seed 001 sections 5.1 and 5.5.1), against the truth.
//
// True TTC (seed 001 eq. 13 on the truth): at each of the ego's warning records' stamps t, the ego's lane is the
// path it truly drives from t on (its truth poses, lookahead_m of it; extended straight along its last heading
// where the truth ends). Every other truth vehicle and mover whose box (corners in path coordinates s along
// the path, l to its left) overlaps |l| <= corridor_half_width_m with its centre ahead of the ego's front bumper
// is in the lane; the nearest (smallest gap g, front bumper to the box's nearest corner along the path) is the
// object ahead, and TTC = g / (v_ego - v_object), v_object along the path's tangent, while closing by at least
// min_closing_speed_mps (else none).
//
// Events: maximal runs of records whose true TTC is below the file's ttc_warning_s, runs less than window_s
// apart joined; an event's crossing time t_c is where the true TTC crosses ttc_warning_s (linear between the
// last record at or above it and the first below; the first record's stamp if the run starts the records).
// Warning episodes: maximal runs of records holding a WARNING-level entry, runs less than episode_merge_s apart
// joined (a warning raised again within that is the same one), separately for `cooperative` and `own_sensors`.
//   lead time of an event = t_c - the start of the earliest episode that overlaps [t_c - window_s, event end];
//   positive: warned before the true TTC crossed the threshold; negative: late; none: missed.
//   warning_lead_time_s from the cooperative episodes, no_cooperation_lead_time_s from own_sensors.
//   a false warning: an episode [a, b] with no record in [a - window_s, b + window_s] whose true TTC is below
//   the file's ttc_caution_s; false_warnings_per_hour = false episodes / the hours of records (records x
//   interval_s).
//   TTC error: at each record with a true TTC of at most max_ttc_s, the entry that is the truth's object ahead
//   (a fleet vehicle: is_vehicle and source_vehicle_id its id; else the entry whose centre is within
//   match_gate_m of the truth object's centre in the true ego frame, the nearest) and has a TTC: its TTC minus
//   the true one; ttc_rmse_s over every such pair.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/eval/warnings_file.h"
#include "core/io/tum_trajectory.h"

namespace fleetslam {

// A truth vehicle or mover: its poses (the box centre is center_offset_m ahead of each) and box.
struct WarningTruthActor {
  std::string id;  // a vehicle's id, or "mover <index> (<kind>)"
  bool is_vehicle = false;
  std::vector<StampedPose2d> poses;  // T_world_actor in stamp order
  double length_m = 0.0, width_m = 0.0, center_offset_m = 0.0;
};

struct WarningMetricsOptions {
  double corridor_half_width_m = 1.5;  // as the engine's corridor (engine.merged_view.warnings)
  double lookahead_m = 150.0;
  double min_closing_speed_mps = 0.5;
  double window_s = 3.0;
  double episode_merge_s = 1.0;
  double max_ttc_s = 10.0;
  double match_gate_m = 3.0;
  double max_pose_gap_s = 0.5;  // truth poses further apart than this are not interpolated

  bool IsValid(std::string* error) const;
};

struct TrueTtc {
  int64_t stamp_ns = 0;
  bool ego_known = false;              // the truth has the ego's pose at the stamp
  std::optional<std::string> object;   // the truth's object ahead in the lane
  bool object_is_vehicle = false;
  double gap_m = 0.0, closing_speed_mps = 0.0;
  double object_x_m = 0.0, object_y_m = 0.0;  // its centre in the true ego frame
  std::optional<double> ttc_s;
};

// The true TTC of `ego` at each stamp (eq. 13; see above); `others` are every other truth vehicle and mover.
std::vector<TrueTtc> TrueTimeToCollision(const WarningTruthActor& ego, const std::vector<WarningTruthActor>& others,
                                         const std::vector<int64_t>& stamps_ns, const WarningMetricsOptions& options);

struct CollisionEvent {
  int64_t crossing_ns = 0, end_ns = 0;
  std::string object;
  double min_true_ttc_s = 0.0;
  std::optional<double> lead_time_s, no_cooperation_lead_time_s;
};

struct WarningEpisode {
  int64_t start_ns = 0, end_ns = 0;
  bool false_warning = false;
};

struct EgoWarningMetrics {
  std::string ego_id;
  std::size_t records = 0;
  double hours = 0.0;
  std::vector<CollisionEvent> events;
  std::vector<WarningEpisode> cooperative, own_sensors;
  std::size_t ttc_pairs = 0, no_cooperation_ttc_pairs = 0;
  double ttc_sum_sq_s2 = 0.0, no_cooperation_ttc_sum_sq_s2 = 0.0;
  std::optional<double> min_true_ttc_s;
};

struct WarningMetrics {
  std::vector<EgoWarningMetrics> egos;
  // Over every ego: means over the events that have a lead time (the gain over those that have both).
  std::optional<double> warning_lead_time_s, no_cooperation_lead_time_s, lead_time_gain_s;
  std::size_t events = 0, missed_events = 0, no_cooperation_missed_events = 0;
  std::size_t warnings = 0, no_cooperation_warnings = 0, false_warnings = 0, no_cooperation_false_warnings = 0;
  double hours = 0.0;
  double false_warnings_per_hour = 0.0, no_cooperation_false_warnings_per_hour = 0.0;
  std::optional<double> ttc_rmse_s, no_cooperation_ttc_rmse_s;
  std::size_t ttc_pairs = 0, no_cooperation_ttc_pairs = 0;
};

// The metrics of `egos` (each an ego id of `file` with its truth; the others are every other actor of the
// truth). INVALID_ARGUMENT for invalid options, an ego the file does not hold or a duplicate.
StatusOr<WarningMetrics> EvaluateWarnings(const WarningsLog& file, const std::vector<WarningTruthActor>& actors,
                                          const std::vector<std::string>& egos, const WarningMetricsOptions& options);

}  // namespace fleetslam
