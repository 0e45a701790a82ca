// Test support (header-only, tests only; plain text, no Prometheus library): the samples of a Prometheus text
// exposition, `name{labels}` -> value, comments left out. Used on ServerMetrics::ToText() and on a scrape of
// the metrics endpoint.
#pragma once

#include <map>
#include <sstream>
#include <string>

namespace fleetslam::testing {

inline std::map<std::string, double> PrometheusSamples(const std::string& text) {
  std::map<std::string, double> samples;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.rfind(' ');
    samples[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return samples;
}

}  // namespace fleetslam::testing
