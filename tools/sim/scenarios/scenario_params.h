// The key=value parameters of a scenario spec (NAME:key=value,key=value). Each scenario asks for the keys
// it understands; a key nobody asked for is an error, as are malformed and out-of-range values.
#pragma once

#include <map>
#include <set>
#include <string>

#include "core/common/status.h"

namespace fleetslam::sim {

class ScenarioParams {
 public:
  static StatusOr<ScenarioParams> Parse(const std::string& text);

  bool Has(const std::string& key) const { return values_.count(key) > 0; }
  StatusOr<int> Int(const std::string& key, int default_value, int min_value, int max_value);
  // A finite number in [min_value, max_value].
  StatusOr<double> Double(const std::string& key, double default_value, double min_value, double max_value);
  std::string String(const std::string& key, const std::string& default_value);
  // An error naming the first key no scenario code asked for.
  Status CheckAllUsed(const std::string& scenario, const std::string& accepted) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> used_;
};

}  // namespace fleetslam::sim
