// warnings.json: the collision warnings of a run (`fleetslam run --out DIR`), assessed by the engine every
// engine.merged_view.warning_interval_s of the data (FleetEngine::AssessWarnings), read by
// `fleetslam eval warnings --run DIR` (core/eval/warnings_file.h; WarningsFileTest checks that the two agree):
//   {"interval_s": 0.1, "ttc_warning_s": 2.0, "ttc_caution_s": 3.0,
//    "vehicles": {"<ego id>": [{"stamp_ns": N, "cooperative": [W, ...], "own_sensors": [W, ...]}, ...]}}
//   W = {"level": "none" | "caution" | "warning", "source_vehicle_id", "object_id", "is_vehicle",
//        "occluded_from_ego", "gap_m", "closing_speed_mps", "ttc_s": number or null, "safe_gap_m",
//        "x_m", "y_m"}   (x_m, y_m: the object's centre in the ego frame at stamp_ns)
// One record per ego and assessment, in stamp order; `cooperative` from the merged view of the ego's map,
// `own_sensors` from the ego's radars alone; both soonest first, objects ahead in the corridor with nothing due
// (level "none") included.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/engine/engine_listener.h"
#include "core/engine/merged_view.h"

namespace fleetslam {

inline constexpr char kWarningsFileName[] = "warnings.json";

nlohmann::json WarningAssessmentJson(const WarningAssessment& assessment);

// The records of a run, by ego, in the order they are added.
class WarningsFile {
 public:
  // An assessment; one at the same stamp as the ego's previous record (no new data since) is not kept again.
  void Add(const WarningEvent& event);
  std::size_t size() const { return records_; }
  nlohmann::json ToJson(const MergedViewOptions& options) const;

 private:
  std::map<std::string, std::vector<WarningEvent>> events_;
  std::size_t records_ = 0;
};

}  // namespace fleetslam
