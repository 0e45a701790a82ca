#include "client/commands/warning_text.h"

#include <cstdio>

namespace fleetslam::cli {

const char* WarningLevelLabel(v1::WarningLevel level) {
  switch (level) {
    case v1::WARNING_LEVEL_WARNING: return "WARNING";
    case v1::WARNING_LEVEL_CAUTION: return "caution";
    default: return "none";
  }
}

std::string ObjectLabel(const std::string& source_vehicle_id, uint64_t object_id) {
  return object_id == 0 ? source_vehicle_id : source_vehicle_id + " #" + std::to_string(object_id);
}

std::string WarningLine(const v1::CollisionWarning& w) {
  char ttc[32] = "none (not closing)";
  if (w.has_time_to_collision_s()) std::snprintf(ttc, sizeof(ttc), "%.2f s", w.time_to_collision_s());
  char line[256];
  std::snprintf(line, sizeof(line), "%-7s %-16s gap %.1f m, TTC %s, safe gap %.1f m, closing %.1f m/s%s",
                WarningLevelLabel(w.level()), ObjectLabel(w.seen_by_vehicle_id(), w.object_id()).c_str(), w.distance_m(),
                ttc, w.safe_gap_m(), w.closing_speed_mps(), w.occluded_from_ego() ? ", occluded from the ego" : "");
  return line;
}

}  // namespace fleetslam::cli
