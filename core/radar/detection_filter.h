// Validity filtering of one radar scan, per sensor model.
//
// Stage 1 (FilterScan) needs only the scan and its mount: finite values, range / field-of-view gates, RCS
// threshold, the ARS 408 cluster states of seed 000 section 3.1, a bound on |range rate| that no static or
// moving target can exceed, and the double bounces of seed 003 section 3.1.1 (a ghost at an integer multiple
// n of a true detection's range, on the same bearing, with n times its range rate).
// Stage 2 (RejectInterference) runs once the radar's own velocity is known (ego-velocity estimate or
// odometry): radar interference (seed 003 section 3.1.1) produces range rates "calculated with the wrong
// transmitted frequency", inconsistent with a static target (seed 003 eq. 4.14) and with any plausibly moving
// one: |r_dot - r_dot_static| > max_target_speed_mps.
// Every rejection is counted by reason.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/radar/ars408.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

enum class RejectReason : uint8_t {
  kKept = 0,
  kNonFinite,
  kRange,
  kAzimuth,
  kElevation,
  kRcs,
  kAmbigState,          // ARS 408 ClusterAmbigState not in the keep-set
  kInvalidState,        // ARS 408 ClusterInvalidState not in the keep-set
  kFalseAlarm,          // ARS 408 pdh0 above the configured maximum
  kRangeRateBound,      // |range rate| above max ego speed + max target speed
  kDoubleBounce,
  kInterference,
  kNumReasons,
};
inline constexpr int kNumRejectReasons = static_cast<int>(RejectReason::kNumReasons);

const char* RejectReasonName(RejectReason reason);  // "kept", "range", "double_bounce", ...

struct FilterCounts {
  int input = 0;
  std::array<int, kNumRejectReasons> by_reason{};  // by_reason[kKept] = detections kept

  int kept() const { return by_reason[0]; }
  int rejected() const { return input - kept(); }
  void Add(const FilterCounts& other);
};

// Which checks apply to one sensor model.
struct ModelRules {
  bool use_cluster_states = false;    // ARS 408 ambiguity / invalid state / pdh0 (seed 000 section 3.1)
  bool reject_double_bounces = true;  // seed 003 section 3.1.1
  bool reject_interference = true;    // needs range rate; skipped for sensors without Doppler
  double min_rcs_dbsm = -std::numeric_limits<double>::infinity();  // -inf: no RCS threshold
};

struct DetectionFilterOptions {
  // ARS 408 keep-sets (seed 000 section 3.1) and the highest false-alarm code kept (7 = keep all).
  ars408::StateSet ars408_keep_ambig = ars408::Seed000AmbigKeepSet();
  ars408::StateSet ars408_keep_invalid = ars408::Seed000InvalidKeepSet();
  uint32_t ars408_max_pdh0 = ars408::kPdh0Max;

  ModelRules ars408_rules{true, true, true};
  ModelRules delphi_srr_rules{false, true, true};    // seed 003's sensor: no cluster states, 64 detections
  ModelRules generic_radar_rules{false, true, true};
  ModelRules generic_range_rules{false, true, false};  // no range rate: no Doppler checks

  // Double bounce: |r_ghost - n r_true| <= tolerance, |azimuth difference| <= tolerance, and, with Doppler,
  // |r_dot_ghost - n r_dot_true| <= tolerance; n = 2..max_multiple.
  int double_bounce_max_multiple = 3;
  double double_bounce_range_tolerance_m = 0.4;
  double double_bounce_azimuth_tolerance_rad = 0.03;
  double double_bounce_range_rate_tolerance_mps = 0.4;

  // Plausibility bounds (m/s over ground): fastest vehicle this rig drives at and fastest other road user.
  double max_ego_speed_mps = 70.0;
  double max_target_speed_mps = 50.0;

  const ModelRules& RulesFor(RadarModel model) const;
  bool IsValid(std::string* error) const;
};

// Verdict per detection (same order as the scan) and the counts.
struct ScanFilterResult {
  std::vector<RejectReason> verdict;
  FilterCounts counts;

  bool kept(size_t i) const { return verdict[i] == RejectReason::kKept; }
};

// Stage 1. The mount's gates apply when set (max_range_m > 0, azimuth_fov_rad > 0, elevation_fov_rad > 0).
ScanFilterResult FilterScan(const RadarScan& scan, const RadarMount& mount, const DetectionFilterOptions& options);

// Stage 2: rejects kept detections whose range rate differs from the static prediction -(v_s . u) by more
// than max_target_speed_mps. `sensor_velocity_sensor_mps` is the radar's velocity over ground in its own
// frame (seed 003 eq. 3.14-3.15). No-op for sensors without range rate or with interference rules off.
void RejectInterference(const RadarScan& scan, const RadarMount& mount,
                        const Eigen::Vector2d& sensor_velocity_sensor_mps, const DetectionFilterOptions& options,
                        ScanFilterResult* result);

}  // namespace fleetslam
