// Strict reading of one YAML mapping: typed values with range checks, and unknown keys reported as errors
// with the file, key path and line. Used by every config loader so they all fail the same way.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>

#include "core/common/status.h"

namespace fleetslam {

class YamlSection {
 public:
  // `node` must be a map or undefined/null (an absent section: every Get keeps its default).
  YamlSection(YAML::Node node, std::string file, std::string path);

  // Reads `key` into *value if present (absent keys keep the default already in *value).
  Status Get(const std::string& key, double* value, double lo, double hi);
  Status Get(const std::string& key, float* value, float lo, float hi);
  Status Get(const std::string& key, int* value, int lo, int hi);
  Status Get(const std::string& key, std::size_t* value, std::size_t lo, std::size_t hi);
  Status Get(const std::string& key, std::string* value);
  Status Get(const std::string& key, bool* value);
  StatusOr<YamlSection> Child(const std::string& key);
  // The raw node under `key` (undefined if absent), for lists; marks the key as known.
  YAML::Node Raw(const std::string& key);
  // INVALID_ARGUMENT for the first key that no Get / Child asked for.
  Status CheckNoUnknownKeys() const;
  // A key this section had in an earlier release: CheckNoUnknownKeys names its new name instead of refusing
  // it as unknown.
  void Renamed(const std::string& old_key, const std::string& new_key) { renamed_[old_key] = new_key; }
  // OK if the node itself is a map (or absent).
  Status CheckIsMap() const;
  // "file:line: path.key" for error messages about `key` (the line of the key's value when present).
  std::string Where(const std::string& key) const;
  // The same for a key below this section's children, by its dotted path ("tracker.gate_chi2"), with the line
  // of the deepest part present.
  std::string WherePath(const std::string& key_path) const;

 private:
  std::string Where(const YAML::Node& n, const std::string& key) const;
  template <typename T>
  Status GetNumber(const std::string& key, T* value, T lo, T hi);

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> known_;
  std::map<std::string, std::string> renamed_;  // old key -> new key
};

}  // namespace fleetslam
