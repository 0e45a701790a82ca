#include "core/config/yaml_section.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fleetslam {

YamlSection::YamlSection(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

std::string YamlSection::Where(const YAML::Node& n, const std::string& key) const {
  std::ostringstream s;
  s << file_;
  if (n.IsDefined() && n.Mark().line >= 0) s << ":" << (n.Mark().line + 1);
  s << ": " << (path_.empty() ? key : path_ + "." + key);
  return s.str();
}

std::string YamlSection::Where(const std::string& key) const {
  return Where(node_.IsMap() ? node_[key] : YAML::Node(), key);
}

std::string YamlSection::WherePath(const std::string& key_path) const {
  YAML::Node deepest;
  YAML::Node node = node_;
  for (std::size_t begin = 0; begin <= key_path.size();) {
    const std::size_t end = std::min(key_path.find('.', begin), key_path.size());
    if (!node.IsMap()) break;
    const YAML::Node child = static_cast<const YAML::Node&>(node)[key_path.substr(begin, end - begin)];
    if (!child.IsDefined()) break;
    deepest.reset(child);
    node.reset(child);
    begin = end + 1;
  }
  return Where(deepest, key_path);
}

Status YamlSection::CheckIsMap() const {
  if (!node_.IsDefined() || node_.IsNull() || node_.IsMap()) return Status::Ok();
  return InvalidArgument(Where(node_, "") + ": expected a mapping of keys to values");
}

template <typename T>
Status YamlSection::GetNumber(const std::string& key, T* value, T lo, T hi) {
  known_.insert(key);
  if (!node_.IsMap()) return Status::Ok();
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) return Status::Ok();
  T v{};
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
    v = n.as<T>();
  } catch (const YAML::Exception&) {
    return InvalidArgument(Where(n, key) + ": \"" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) +
                           "\" is not a valid number of the expected type");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) return InvalidArgument(Where(n, key) + ": must be finite");
  }
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << Where(n, key) << ": " << v << " outside [" << lo << ", " << hi << "]";
    return InvalidArgument(s.str());
  }
  *value = v;
  return Status::Ok();
}

Status YamlSection::Get(const std::string& key, double* value, double lo, double hi) { return GetNumber(key, value, lo, hi); }
Status YamlSection::Get(const std::string& key, float* value, float lo, float hi) { return GetNumber(key, value, lo, hi); }
Status YamlSection::Get(const std::string& key, int* value, int lo, int hi) { return GetNumber(key, value, lo, hi); }
Status YamlSection::Get(const std::string& key, std::size_t* value, std::size_t lo, std::size_t hi) {
  return GetNumber(key, value, lo, hi);
}

Status YamlSection::Get(const std::string& key, std::string* value) {
  known_.insert(key);
  if (!node_.IsMap()) return Status::Ok();
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) return Status::Ok();
  if (!n.IsScalar()) return InvalidArgument(Where(n, key) + ": expected a string");
  *value = n.Scalar();
  return Status::Ok();
}

Status YamlSection::Get(const std::string& key, bool* value) {
  known_.insert(key);
  if (!node_.IsMap()) return Status::Ok();
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) return Status::Ok();
  try {
    *value = n.as<bool>();
  } catch (const YAML::Exception&) {
    return InvalidArgument(Where(n, key) + ": expected true or false");
  }
  return Status::Ok();
}

StatusOr<YamlSection> YamlSection::Child(const std::string& key) {
  known_.insert(key);
  YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  YamlSection child(n, file_, path_.empty() ? key : path_ + "." + key);
  FLEETSLAM_RETURN_IF_ERROR(child.CheckIsMap());
  return child;
}

YAML::Node YamlSection::Raw(const std::string& key) {
  known_.insert(key);
  return node_.IsMap() ? node_[key] : YAML::Node();
}

Status YamlSection::CheckNoUnknownKeys() const {
  if (!node_.IsMap()) return Status::Ok();
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (const auto renamed = renamed_.find(key); renamed != renamed_.end() && known_.count(key) == 0) {
      return InvalidArgument(Where(kv.first, key) + ": renamed to " + renamed->second);
    }
    if (known_.count(key) == 0) {
      std::string allowed;
      for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      return InvalidArgument(Where(kv.first, key) + ": unknown key (known here: " + allowed + ")");
    }
  }
  return Status::Ok();
}

}  // namespace fleetslam
