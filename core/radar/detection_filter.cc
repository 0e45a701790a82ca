#include "core/radar/detection_filter.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/math.h"

namespace fleetslam {
namespace {

bool Finite(const RadarDetection& d) {
  return std::isfinite(d.range_m) && std::isfinite(d.azimuth_rad) && std::isfinite(d.rcs_dbsm) &&
         (!d.elevation_rad || std::isfinite(*d.elevation_rad)) &&
         (!d.range_rate_mps || std::isfinite(*d.range_rate_mps));
}

RejectReason CheckDetection(const RadarDetection& d, const RadarMount& mount, const ModelRules& rules,
                            const DetectionFilterOptions& options) {
  if (!Finite(d)) return RejectReason::kNonFinite;
  if (d.range_m < mount.min_range_m || (mount.max_range_m > 0.0 && d.range_m > mount.max_range_m) ||
      d.range_m <= 0.0) {
    return RejectReason::kRange;
  }
  if (mount.azimuth_fov_rad > 0.0 && std::abs(NormalizeAngle(d.azimuth_rad)) > 0.5 * mount.azimuth_fov_rad) {
    return RejectReason::kAzimuth;
  }
  if (d.elevation_rad && mount.elevation_fov_rad > 0.0 && std::abs(*d.elevation_rad) > 0.5 * mount.elevation_fov_rad) {
    return RejectReason::kElevation;
  }
  if (d.rcs_dbsm < rules.min_rcs_dbsm) return RejectReason::kRcs;
  if (rules.use_cluster_states && d.ars408) {
    // Seed 000 section 3.1: keep only the listed ambiguity and validity states.
    if (!options.ars408_keep_ambig.Contains(d.ars408->ambig_state)) return RejectReason::kAmbigState;
    if (!options.ars408_keep_invalid.Contains(d.ars408->invalid_state)) return RejectReason::kInvalidState;
    if (d.ars408->pdh0 > options.ars408_max_pdh0) return RejectReason::kFalseAlarm;
  }
  if (rules.reject_interference && mount.HasRangeRate() && d.range_rate_mps &&
      std::abs(*d.range_rate_mps) > options.max_ego_speed_mps + options.max_target_speed_mps) {
    return RejectReason::kRangeRateBound;
  }
  return RejectReason::kKept;
}

// Seed 003 section 3.1.1: a double bounce travels radar -> object -> vehicle -> object -> radar, so it
// appears on the bearing of a true detection at n times its range (and, for Doppler, n times its range rate).
void MarkDoubleBounces(const RadarScan& scan, bool use_range_rate, const DetectionFilterOptions& options,
                       ScanFilterResult* result) {
  std::vector<int> by_range;
  for (size_t i = 0; i < scan.detections.size(); ++i) {
    if (result->kept(i)) by_range.push_back(static_cast<int>(i));
  }
  if (by_range.size() < 2) return;
  const auto& dets = scan.detections;
  std::sort(by_range.begin(), by_range.end(), [&](int a, int b) { return dets[a].range_m < dets[b].range_m; });
  std::vector<int> ghosts;
  for (int j : by_range) {
    const RadarDetection& ghost = dets[j];
    bool is_ghost = false;
    for (int n = 2; n <= options.double_bounce_max_multiple && !is_ghost; ++n) {
      const double tol_m = options.double_bounce_range_tolerance_m / n;
      const double lo = ghost.range_m / n - tol_m, hi = ghost.range_m / n + tol_m;
      auto it = std::lower_bound(by_range.begin(), by_range.end(), lo,
                                 [&](int a, double r) { return dets[a].range_m < r; });
      for (; it != by_range.end() && dets[*it].range_m <= hi && !is_ghost; ++it) {
        const RadarDetection& truth = dets[*it];
        if (*it == j) continue;
        if (std::abs(NormalizeAngle(truth.azimuth_rad - ghost.azimuth_rad)) >
            options.double_bounce_azimuth_tolerance_rad) {
          continue;
        }
        if (use_range_rate && truth.range_rate_mps && ghost.range_rate_mps &&
            std::abs(*ghost.range_rate_mps - n * *truth.range_rate_mps) >
                options.double_bounce_range_rate_tolerance_mps) {
          continue;
        }
        is_ghost = true;
      }
    }
    if (is_ghost) ghosts.push_back(j);
  }
  for (int j : ghosts) result->verdict[j] = RejectReason::kDoubleBounce;
}

void Recount(ScanFilterResult* result) {
  result->counts.by_reason.fill(0);
  result->counts.input = static_cast<int>(result->verdict.size());
  for (RejectReason r : result->verdict) ++result->counts.by_reason[static_cast<int>(r)];
}

}  // namespace

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kKept: return "kept";
    case RejectReason::kNonFinite: return "non_finite";
    case RejectReason::kRange: return "range";
    case RejectReason::kAzimuth: return "azimuth";
    case RejectReason::kElevation: return "elevation";
    case RejectReason::kRcs: return "rcs";
    case RejectReason::kAmbigState: return "ambig_state";
    case RejectReason::kInvalidState: return "invalid_state";
    case RejectReason::kFalseAlarm: return "false_alarm";
    case RejectReason::kRangeRateBound: return "range_rate_bound";
    case RejectReason::kDoubleBounce: return "double_bounce";
    case RejectReason::kInterference: return "interference";
    case RejectReason::kNumReasons: break;
  }
  return "unknown";
}

void FilterCounts::Add(const FilterCounts& other) {
  input += other.input;
  for (int i = 0; i < kNumRejectReasons; ++i) by_reason[i] += other.by_reason[i];
}

const ModelRules& DetectionFilterOptions::RulesFor(RadarModel model) const {
  switch (model) {
    case RadarModel::kContinentalArs408: return ars408_rules;
    case RadarModel::kDelphiSrr: return delphi_srr_rules;
    case RadarModel::kGenericRange: return generic_range_rules;
    case RadarModel::kGenericRadar:
    case RadarModel::kUnspecified: break;
  }
  return generic_radar_rules;
}

bool DetectionFilterOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) { if (error) *error = m; return false; };
  if (double_bounce_max_multiple < 2) return fail("double_bounce_max_multiple: must be >= 2");
  if (!(double_bounce_range_tolerance_m > 0.0)) return fail("double_bounce_range_tolerance_m: must be > 0");
  if (!(double_bounce_azimuth_tolerance_rad > 0.0)) return fail("double_bounce_azimuth_tolerance_rad: must be > 0");
  if (!(double_bounce_range_rate_tolerance_mps > 0.0)) {
    return fail("double_bounce_range_rate_tolerance_mps: must be > 0");
  }
  if (!(max_ego_speed_mps > 0.0)) return fail("max_ego_speed_mps: must be > 0");
  if (!(max_target_speed_mps > 0.0)) return fail("max_target_speed_mps: must be > 0");
  if (ars408_max_pdh0 > ars408::kPdh0Max) return fail("ars408_max_pdh0: must be <= 7");
  return true;
}

ScanFilterResult FilterScan(const RadarScan& scan, const RadarMount& mount, const DetectionFilterOptions& options) {
  const ModelRules& rules = options.RulesFor(mount.model);
  ScanFilterResult result;
  result.verdict.resize(scan.detections.size());
  for (size_t i = 0; i < scan.detections.size(); ++i) {
    result.verdict[i] = CheckDetection(scan.detections[i], mount, rules, options);
  }
  if (rules.reject_double_bounces) MarkDoubleBounces(scan, mount.HasRangeRate(), options, &result);
  Recount(&result);
  return result;
}

void RejectInterference(const RadarScan& scan, const RadarMount& mount,
                        const Eigen::Vector2d& sensor_velocity_sensor_mps, const DetectionFilterOptions& options,
                        ScanFilterResult* result) {
  if (!mount.HasRangeRate() || !options.RulesFor(mount.model).reject_interference) return;
  bool changed = false;
  for (size_t i = 0; i < scan.detections.size(); ++i) {
    const RadarDetection& d = scan.detections[i];
    if (!result->kept(i) || !d.range_rate_mps) continue;
    const double cos_el = d.elevation_rad ? std::cos(*d.elevation_rad) : 1.0;
    const Eigen::Vector2d u(cos_el * std::cos(d.azimuth_rad), cos_el * std::sin(d.azimuth_rad));
    const double static_range_rate_mps = -sensor_velocity_sensor_mps.dot(u);  // seed 003 eq. 4.14
    if (std::abs(*d.range_rate_mps - static_range_rate_mps) > options.max_target_speed_mps) {
      result->verdict[i] = RejectReason::kInterference;
      changed = true;
    }
  }
  if (changed) Recount(result);
}

}  // namespace fleetslam
