#include "core/engine/collision_warning.h"

#include <algorithm>
#include <limits>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

struct Footprint {
  double min_x = std::numeric_limits<double>::infinity(), max_x = -std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity(), max_y = -std::numeric_limits<double>::infinity();
};

// The box's extent in the ego frame: its four corners.
Footprint FootprintOf(const MergedObject& o) {
  Footprint f;
  for (const double a : {-0.5, 0.5}) {
    for (const double b : {-0.5, 0.5}) {
      const Eigen::Vector2d c = o.T_ego_object * Eigen::Vector2d(a * o.length_m, b * o.width_m);
      f.min_x = std::min(f.min_x, c.x());
      f.max_x = std::max(f.max_x, c.x());
      f.min_y = std::min(f.min_y, c.y());
      f.max_y = std::max(f.max_y, c.y());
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

bool CollisionWarningOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("corridor_half_width_m", corridor_half_width_m)
      .Positive("deceleration_mps2", deceleration_mps2)
      .NonNegative("driver_response_time_s", driver_response_time_s)
      .Positive("ttc_warning_s", ttc_warning_s)
      .AtLeast("ttc_caution_s", ttc_caution_s, "ttc_warning_s", ttc_warning_s)
      .ok();
}

std::vector<CollisionWarning> AssessCollisions(double ego_speed_mps, double ego_front_m,
                                               const std::vector<MergedObject>& objects,
                                               const CollisionWarningOptions& options) {
  std::vector<CollisionWarning> out;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const MergedObject& o = objects[k];
    if (o.T_ego_object.x_m() <= ego_front_m) continue;  // beside or behind the ego
    const Footprint f = FootprintOf(o);
    if (f.max_y < -options.corridor_half_width_m || f.min_y > options.corridor_half_width_m) continue;
    CollisionWarning w;
    w.object_index = k;
    w.source_vehicle_id = o.source_vehicle_id;
    w.object_id = o.object_id;
    w.occluded_from_ego = !o.seen_by_ego;
    w.gap_m = std::max(0.0, f.min_x - ego_front_m);
    w.closing_speed_mps = ego_speed_mps - o.velocity_ego_mps.x();
    if (w.closing_speed_mps > 0.0) {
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
