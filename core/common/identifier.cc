#include "core/common/identifier.h"

#include <cctype>

namespace fleetslam {

Status ValidateIdentifier(const std::string& field, const std::string& id) {
  if (id.empty()) return InvalidArgument(field + ": must not be empty");
  if (id.size() > kMaxIdentifierLength) {
    return InvalidArgument(field + ": longer than " + std::to_string(kMaxIdentifierLength) + " characters");
  }
  for (char c : id) {
    const auto u = static_cast<unsigned char>(c);
    if (!std::isalnum(u) && c != '.' && c != '_' && c != '-') {
      return InvalidArgument(field + ": \"" + id + "\" has a character outside [A-Za-z0-9._-]");
    }
  }
  return Status::Ok();
}

}  // namespace fleetslam
