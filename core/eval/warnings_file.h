// warnings.json as `fleetslam eval warnings` reads it (client/warnings_file.h writes it): the collision warnings a
// run (`fleetslam run --out DIR`) evaluated for every vehicle of a map
// frame at a fixed rate of its data time, read by `fleetslam eval warnings --run DIR` (warning_metrics.h):
//   {"interval_s": 0.1, "ttc_warning_s": 2.0, "ttc_caution_s": 3.0,
//    "vehicles": {"<ego id>": [{"stamp_ns": N, "cooperative": [W, ...], "own_sensors": [W, ...]}, ...]}}
//   W = {"level": "none" | "caution" | "warning", "source_vehicle_id": str, "object_id": int, "is_vehicle": bool,
//        "occluded_from_ego": bool, "gap_m": g, "closing_speed_mps": dv, "ttc_s": number or null,
//        "safe_gap_m": r, "x_m": x, "y_m": y}
// One record per ego per evaluation; `cooperative` is AssessCollisions (core/engine/collision_warning.h) on the
// merged view of all the map's vehicles, `own_sensors` the same on a view of the ego alone (its own radar tracks);
// both soonest first, NONE-level entries included. x_m, y_m: the object's centre in the ego frame at stamp_ns.
// Every key above is required; other keys are ignored.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace fleetslam {

enum class WarningEntryLevel { kNone, kCaution, kWarning };

struct WarningEntry {
  WarningEntryLevel level = WarningEntryLevel::kNone;
  std::string source_vehicle_id;
  uint64_t object_id = 0;
  bool is_vehicle = false;
  bool occluded_from_ego = false;
  double gap_m = 0.0, closing_speed_mps = 0.0, safe_gap_m = 0.0;
  std::optional<double> ttc_s;
  double x_m = 0.0, y_m = 0.0;  // ego frame at the record's stamp
};

struct WarningRecord {
  int64_t stamp_ns = 0;
  std::vector<WarningEntry> cooperative, own_sensors;
};

struct WarningsLog {
  double interval_s = 0.0, ttc_warning_s = 0.0, ttc_caution_s = 0.0;
  std::map<std::string, std::vector<WarningRecord>> vehicles;  // by ego id, records in stamp order
};

// INVALID_ARGUMENT naming `source` and the place (vehicles.<id>[k].cooperative[i].level) when the text is not
// such a file, or an ego's stamps do not increase.
StatusOr<WarningsLog> ParseWarningsFile(const std::string& text, const std::string& source);

}  // namespace fleetslam
