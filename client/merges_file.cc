#include "client/merges_file.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace fleetslam {
namespace {

using nlohmann::json;

// A number, or nothing when the key is absent or null; INVALID_ARGUMENT (via `bad`) when it is something else.
bool OptionalNumber(const json& entry, const char* key, std::optional<double>* out) {
  const auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return true;
  if (!it->is_number()) return false;
  *out = it->get<double>();
  return true;
}

}  // namespace

StatusOr<MergesFile> ParseMergesFile(const std::string& text, const std::string& source) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return InvalidArgument(source + ": not JSON");
  if (!j.is_object()) return InvalidArgument(source + ": expected an object {\"map_id\", \"vehicles\": [...]}");
  MergesFile out;
  if (const auto it = j.find("map_id"); it != j.end() && !it->is_null()) {
    if (!it->is_string()) return InvalidArgument(source + ": map_id must be a string");
    out.map_id = it->get<std::string>();
  }
  const auto vehicles = j.find("vehicles");
  if (vehicles == j.end() || !vehicles->is_array()) return InvalidArgument(source + ": \"vehicles\" must be a list");
  for (std::size_t i = 0; i < vehicles->size(); ++i) {
    const json& e = (*vehicles)[i];
    const std::string where = source + ": vehicles[" + std::to_string(i) + "]";
    if (!e.is_object()) return InvalidArgument(where + " must be an object");
    const auto id = e.find("vehicle_id");
    if (id == e.end() || !id->is_string() || id->get<std::string>().empty()) {
      return InvalidArgument(where + ": vehicle_id must be a non-empty string");
    }
    const std::string vehicle_id = id->get<std::string>();
    const std::string named = where + " (" + vehicle_id + ")";
    if (out.vehicles.count(vehicle_id)) return InvalidArgument(named + " is listed twice");
    VehicleMergeRecord r;
    const auto merged = e.find("merged");
    if (merged == e.end() || !merged->is_boolean()) return InvalidArgument(named + ": merged must be true or false");
    r.state.merged = merged->get<bool>();
    if (const auto m = e.find("method"); m != e.end() && !m->is_null()) {
      if (!m->is_string()) return InvalidArgument(named + ": method must be a string");
      r.state.method = m->get<std::string>();
    }
    if (const auto a = e.find("attempts"); a != e.end() && !a->is_null()) {
      if (!a->is_number_integer() || a->get<int64_t>() < 0) {
        return InvalidArgument(named + ": attempts must be a non-negative integer");
      }
      r.state.attempts = a->get<int>();
    }
    for (const auto& [key, field] : {std::pair{"merged_at_data_s", &r.state.merged_at_data_s},
                                     std::pair{"mean_attempt_ms", &r.state.mean_attempt_ms},
                                     std::pair{"max_attempt_ms", &r.state.max_attempt_ms}}) {
      if (!OptionalNumber(e, key, field)) return InvalidArgument(named + ": " + key + " must be a number or null");
    }
    if (const auto t = e.find("T_map_vehicle_frame"); t != e.end() && !t->is_null()) {
      std::optional<double> x, y, yaw;
      if (!t->is_object() || !OptionalNumber(*t, "x_m", &x) || !OptionalNumber(*t, "y_m", &y) ||
          !OptionalNumber(*t, "yaw_rad", &yaw) || !x || !y || !yaw) {
        return InvalidArgument(named + ": T_map_vehicle_frame must be {\"x_m\", \"y_m\", \"yaw_rad\"} numbers");
      }
      r.T_map_vehicle_frame = Rigid2d({*x, *y}, *yaw);
    }
    if (const auto c = e.find("covariance"); c != e.end() && !c->is_null()) {
      if (!c->is_array() || c->size() != 9) return InvalidArgument(named + ": covariance must be a list of 9 numbers");
      std::array<double, 9> cov{};
      for (std::size_t k = 0; k < 9; ++k) {
        if (!(*c)[k].is_number()) return InvalidArgument(named + ": covariance must be a list of 9 numbers");
        cov[k] = (*c)[k].get<double>();
      }
      r.covariance = cov;
    }
    out.vehicles.emplace(vehicle_id, std::move(r));
  }
  return out;
}

StatusOr<MergesFile> ReadMergesFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) return NotFound("cannot read " + path);
  std::stringstream text;
  text << f.rdbuf();
  return ParseMergesFile(text.str(), path);
}

}  // namespace fleetslam
