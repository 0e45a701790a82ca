#include "client/warnings_file.h"

namespace fleetslam {

nlohmann::json WarningAssessmentJson(const WarningAssessment& assessment) {
  nlohmann::json out = nlohmann::json::array();
  for (const CollisionWarning& w : assessment.warnings) {
    const MergedObject& o = assessment.objects.at(w.object_index);
    out.push_back({{"level", WarningLevelName(w.level)},
                   {"source_vehicle_id", w.source_vehicle_id},
                   {"object_id", w.object_id},
                   {"is_vehicle", o.is_vehicle},
                   {"occluded_from_ego", w.occluded_from_ego},
                   {"gap_m", w.gap_m},
                   {"closing_speed_mps", w.closing_speed_mps},
                   {"ttc_s", w.time_to_collision_s ? nlohmann::json(*w.time_to_collision_s) : nlohmann::json()},
                   {"safe_gap_m", w.safe_gap_m},
                   {"x_m", o.T_ego_object.x_m()},
                   {"y_m", o.T_ego_object.y_m()}});
  }
  return out;
}

void WarningsFile::Add(const WarningEvent& event) {
  std::vector<WarningEvent>& ego = events_[event.ego_vehicle_id];
  if (!ego.empty() && ego.back().stamp_ns == event.stamp_ns) return;
  ego.push_back(event);
}

std::size_t WarningsFile::size() const {
  std::size_t n = 0;
  for (const auto& [id, events] : events_) n += events.size();
  return n;
}

nlohmann::json WarningsFile::ToJson(const MergedViewOptions& options) const {
  nlohmann::json vehicles = nlohmann::json::object();
  for (const auto& [id, events] : events_) {
    nlohmann::json records = nlohmann::json::array();
    for (const WarningEvent& e : events) {
      records.push_back({{"stamp_ns", e.stamp_ns},
                         {"cooperative", WarningAssessmentJson(e.cooperative)},
                         {"own_sensors", WarningAssessmentJson(e.own_sensors)}});
    }
    vehicles[id] = std::move(records);
  }
  return {{"interval_s", options.warning_interval_s},
          {"ttc_warning_s", options.warnings.ttc_warning_s},
          {"ttc_caution_s", options.warnings.ttc_caution_s},
          {"vehicles", std::move(vehicles)}};
}

}  // namespace fleetslam
