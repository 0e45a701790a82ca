// warnings.json: the collision warnings of a run (`fleetslam run --out DIR`), assessed by the engine every
// engine.merged_view.warning_interval_s of the data (FleetEngine::AssessWarnings): one record per ego and
// assessment, in stamp order, its `cooperative` and `own_sensors` warnings. The format, key by key, is
// core/eval/warnings_file.h's, which `fleetslam eval warnings --run DIR` reads (WarningsFileTest checks that the
// two agree).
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
  std::size_t size() const;
  nlohmann::json ToJson(const MergedViewOptions& options) const;

 private:
  std::map<std::string, std::vector<WarningEvent>> events_;
};

}  // namespace fleetslam
