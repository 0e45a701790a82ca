#include "core/common/identifier.h"

namespace fleetslam {

bool IsIdentifierCharacter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

Status ValidateIdentifier(const std::string& field, const std::string& id) {
  if (id.empty()) return InvalidArgument(field + ": must not be empty");
  if (id.size() > kMaxIdentifierLength) {
    return InvalidArgument(field + ": longer than " + std::to_string(kMaxIdentifierLength) + " characters");
  }
  for (char c : id) {
    if (!IsIdentifierCharacter(c)) {
      return InvalidArgument(field + ": \"" + id + "\" has a character outside [A-Za-z0-9._-]");
    }
  }
  return Status::Ok();
}

std::string SanitizeIdentifier(const std::string& text) {
  std::string id = text.substr(0, kMaxIdentifierLength);
  for (char& c : id) {
    if (!IsIdentifierCharacter(c)) c = '-';
  }
  return id;
}

}  // namespace fleetslam
