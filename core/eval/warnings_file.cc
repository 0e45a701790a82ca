#include "core/eval/warnings_file.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace fleetslam {
namespace {

using nlohmann::json;

// The value at `key` of `j`, which must exist and have the type `check` accepts.
const json& Field(const json& j, const std::string& key, bool (json::*check)() const noexcept, const char* type,
                  const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(where + ": missing \"" + key + "\"");
  const json& v = j.at(key);
  if (!(v.*check)()) throw std::runtime_error(where + "." + key + ": expected " + type);
  return v;
}

double Number(const json& j, const std::string& key, const std::string& where) {
  const double v = Field(j, key, &json::is_number, "a number", where).get<double>();
  if (!std::isfinite(v)) throw std::runtime_error(where + "." + key + ": not finite");
  return v;
}

WarningEntry ParseEntry(const json& j, const std::string& where) {
  WarningEntry e;
  const std::string level = Field(j, "level", &json::is_string, "a string", where).get<std::string>();
  if (level == "none") e.level = WarningEntryLevel::kNone;
  else if (level == "caution") e.level = WarningEntryLevel::kCaution;
  else if (level == "warning") e.level = WarningEntryLevel::kWarning;
  else throw std::runtime_error(where + ".level: \"" + level + "\" is not none, caution or warning");
  e.source_vehicle_id = Field(j, "source_vehicle_id", &json::is_string, "a string", where).get<std::string>();
  e.object_id = Field(j, "object_id", &json::is_number_unsigned, "a non-negative integer", where).get<uint64_t>();
  e.is_vehicle = Field(j, "is_vehicle", &json::is_boolean, "a boolean", where).get<bool>();
  e.occluded_from_ego = Field(j, "occluded_from_ego", &json::is_boolean, "a boolean", where).get<bool>();
  e.gap_m = Number(j, "gap_m", where);
  e.closing_speed_mps = Number(j, "closing_speed_mps", where);
  e.safe_gap_m = Number(j, "safe_gap_m", where);
  if (!j.contains("ttc_s")) throw std::runtime_error(where + ": missing \"ttc_s\"");
  if (!j.at("ttc_s").is_null()) e.ttc_s = Number(j, "ttc_s", where);
  e.x_m = Number(j, "x_m", where);
  e.y_m = Number(j, "y_m", where);
  return e;
}

std::vector<WarningEntry> ParseEntries(const json& record, const std::string& key, const std::string& where) {
  std::vector<WarningEntry> out;
  const json& list = Field(record, key, &json::is_array, "an array", where);
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(ParseEntry(list[i], where + "." + key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace

StatusOr<WarningsLog> ParseWarningsFile(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    WarningsLog f;
    f.interval_s = Number(j, "interval_s", source);
    f.ttc_warning_s = Number(j, "ttc_warning_s", source);
    f.ttc_caution_s = Number(j, "ttc_caution_s", source);
    if (!(f.interval_s > 0.0)) throw std::runtime_error(source + ".interval_s: must be > 0");
    if (!(f.ttc_warning_s > 0.0 && f.ttc_caution_s >= f.ttc_warning_s)) {
      throw std::runtime_error(source + ": expected 0 < ttc_warning_s <= ttc_caution_s");
    }
    for (const auto& [id, records] : Field(j, "vehicles", &json::is_object, "an object", source).items()) {
      const std::string where = source + ".vehicles." + id;
      if (!records.is_array()) throw std::runtime_error(where + ": expected an array");
      std::vector<WarningRecord>& out = f.vehicles[id];
      for (std::size_t k = 0; k < records.size(); ++k) {
        const std::string at = where + "[" + std::to_string(k) + "]";
        WarningRecord r;
        r.stamp_ns = Field(records[k], "stamp_ns", &json::is_number_integer, "an integer", at).get<int64_t>();
        if (!out.empty() && r.stamp_ns <= out.back().stamp_ns) throw std::runtime_error(at + ".stamp_ns: not increasing");
        r.cooperative = ParseEntries(records[k], "cooperative", at);
        r.own_sensors = ParseEntries(records[k], "own_sensors", at);
        out.push_back(std::move(r));
      }
    }
    return f;
  } catch (const std::exception& e) {
    return InvalidArgument(std::string(e.what()).rfind(source, 0) == 0 ? e.what() : source + ": " + e.what());
  }
}

}  // namespace fleetslam
