#include "core/engine/collision_warning.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

struct Footprint {
  double min_s = std::numeric_limits<double>::infinity(), max_s = -std::numeric_limits<double>::infinity();
  double min_l = std::numeric_limits<double>::infinity(), max_l = -std::numeric_limits<double>::infinity();
};

constexpr double kStraightCurvature1pm = 1e-4;  // a 10 km radius
constexpr double kMinTurningSpeedMps = 1.0;

// The box's extent in path coordinates: its four corners'.
Footprint FootprintOf(const MergedObject& o, double kappa_1pm) {
  Footprint f;
  for (const double a : {-0.5, 0.5}) {
    for (const double b : {-0.5, 0.5}) {
      const Eigen::Vector2d c =
          PathCoordinates(o.T_ego_object * Eigen::Vector2d(a * o.length_m, b * o.width_m), kappa_1pm);
      f.min_s = std::min(f.min_s, c.x());
      f.max_s = std::max(f.max_s, c.x());
      f.min_l = std::min(f.min_l, c.y());
      f.max_l = std::max(f.max_l, c.y());
    }
  }
  return f;
}

}  // namespace

const char* WarningLevelName(WarningLevel level) {
  switch (level) {
    case WarningLevel::kNone: return "none";
    case WarningLevel::kCaution: return "caution";
    case WarningLevel::kWarning: return "warning";
  }
  return "none";
}

// On the arc the point at length s is (sin(k s), 1 - cos(k s)) / k, centred at (0, 1 / k): a point's offset from
// the centre, times k, is (sin(k s), -cos(k s)) scaled by k |v|; its distance from the arc is |1 / k| - |v| inward.
Eigen::Vector2d PathCoordinates(const Eigen::Vector2d& p_ego_m, double kappa_1pm) {
  if (std::abs(kappa_1pm) < kStraightCurvature1pm) return p_ego_m;
  const Eigen::Vector2d v = p_ego_m - Eigen::Vector2d(0.0, 1.0 / kappa_1pm);
  const double s_m = std::atan2(kappa_1pm * v.x(), -kappa_1pm * v.y()) / kappa_1pm;
  const double l_m = 1.0 / kappa_1pm - std::copysign(v.norm(), kappa_1pm);
  return {s_m, l_m};
}

bool CollisionWarningOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("corridor_half_width_m", corridor_half_width_m)
      .Positive("deceleration_mps2", deceleration_mps2)
      .NonNegative("driver_response_time_s", driver_response_time_s)
      .Positive("ttc_warning_s", ttc_warning_s)
      .AtLeast("ttc_caution_s", ttc_caution_s, "ttc_warning_s", ttc_warning_s)
      .NonNegative("min_closing_speed_mps", min_closing_speed_mps)
      .NonNegative("oncoming_speed_mps", oncoming_speed_mps)
      .ok();
}

std::vector<CollisionWarning> AssessCollisions(double ego_speed_mps, double ego_yaw_rate_radps, double ego_front_m,
                                               const std::vector<MergedObject>& objects,
                                               const CollisionWarningOptions& options) {
  const double kappa_1pm = ego_speed_mps > kMinTurningSpeedMps ? ego_yaw_rate_radps / ego_speed_mps : 0.0;
  std::vector<CollisionWarning> out;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const MergedObject& o = objects[k];
    const Eigen::Vector2d center = PathCoordinates(o.T_ego_object.translation(), kappa_1pm);
    if (center.x() <= ego_front_m) continue;  // beside or behind the ego
    const Footprint f = FootprintOf(o, kappa_1pm);
    if (f.max_l < -options.corridor_half_width_m || f.min_l > options.corridor_half_width_m) continue;
    const double heading_rad = kappa_1pm * center.x();  // the path's tangent at the object
    const double v_j = o.velocity_ego_mps.dot(Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad)));
    if (v_j < -options.oncoming_speed_mps) continue;  // oncoming traffic
    CollisionWarning w;
    w.object_index = k;
    w.source_vehicle_id = o.source_vehicle_id;
    w.object_id = o.object_id;
    w.occluded_from_ego = !o.seen_by_ego;
    w.gap_m = std::max(0.0, f.min_s - ego_front_m);
    w.closing_speed_mps = ego_speed_mps - v_j;
    if (w.closing_speed_mps >= options.min_closing_speed_mps && w.closing_speed_mps > 0.0) {
      const double dv = w.closing_speed_mps;
      w.time_to_collision_s = w.gap_m / dv;                                                              // eq. 13
      w.safe_gap_m = dv * dv / (2.0 * options.deceleration_mps2) + dv * options.driver_response_time_s;  // eq. 15
      if (*w.time_to_collision_s < options.ttc_warning_s || w.gap_m < w.safe_gap_m) {                    // eq. 14
        w.level = WarningLevel::kWarning;
      } else if (*w.time_to_collision_s < options.ttc_caution_s) {
        w.level = WarningLevel::kCaution;
      }
    }
    out.push_back(std::move(w));
  }
  std::stable_sort(out.begin(), out.end(), [](const CollisionWarning& a, const CollisionWarning& b) {
    const double ta = a.time_to_collision_s.value_or(std::numeric_limits<double>::infinity());
    const double tb = b.time_to_collision_s.value_or(std::numeric_limits<double>::infinity());
    if (ta != tb) return ta < tb;
    return a.gap_m < b.gap_m;
  });
  return out;
}

}  // namespace fleetslam
