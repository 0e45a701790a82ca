#include "tools/sim/scenarios/scenario_params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace fleetslam::sim {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

StatusOr<ScenarioParams> ScenarioParams::Parse(const std::string& text) {
  ScenarioParams p;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      return InvalidArgument("scenario parameter \"" + item + "\" is not key=value");
    }
    if (!p.values_.emplace(item.substr(0, eq), item.substr(eq + 1)).second) {
      return InvalidArgument("scenario parameter " + item.substr(0, eq) + " is given twice");
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return p;
}

StatusOr<int> ScenarioParams::Int(const std::string& key, int default_value, int min_value, int max_value) {
  used_.insert(key);
  const auto it = values_.find(key);
  if (it == values_.end()) return default_value;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end != '\0' || v < min_value || v > max_value) {
    return InvalidArgument("scenario parameter " + key + "=" + it->second + ": expected an integer in [" +
                           std::to_string(min_value) + ", " + std::to_string(max_value) + "]");
  }
  return static_cast<int>(v);
}

StatusOr<double> ScenarioParams::Double(const std::string& key, double default_value, double min_value,
                                       double max_value) {
  used_.insert(key);
  const auto it = values_.find(key);
  if (it == values_.end()) return default_value;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v) || v < min_value || v > max_value) {
    return InvalidArgument("scenario parameter " + key + "=" + it->second + ": expected a number in [" +
                           FormatNumber(min_value) + ", " + FormatNumber(max_value) + "]");
  }
  return v;
}

std::string ScenarioParams::String(const std::string& key, const std::string& default_value) {
  used_.insert(key);
  const auto it = values_.find(key);
  return it == values_.end() ? default_value : it->second;
}

Status ScenarioParams::CheckAllUsed(const std::string& scenario, const std::string& accepted) const {
  for (const auto& [key, value] : values_) {
    if (!used_.count(key)) {
      return InvalidArgument("scenario " + scenario + " has no parameter \"" + key + "\" (accepted: " + accepted + ")");
    }
  }
  return Status::Ok();
}

}  // namespace fleetslam::sim
