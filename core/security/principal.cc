#include "core/security/principal.h"

namespace fleetslam {

const char* RoleName(Role role) {
  switch (role) {
    case Role::kVehicle: return "vehicle";
    case Role::kViewer: return "viewer";
    case Role::kOperator: return "operator";
  }
  return "unknown";
}

std::optional<Role> ParseRole(const std::string& name) {
  if (name == "vehicle") return Role::kVehicle;
  if (name == "viewer") return Role::kViewer;
  if (name == "operator") return Role::kOperator;
  return std::nullopt;
}

std::string Describe(const Principal& principal) {
  std::string s = "\"" + principal.name + "\" (role " + RoleName(principal.role);
  if (!principal.scope.empty()) {
    s += ", scope ";
    for (std::size_t i = 0; i < principal.scope.size(); ++i) s += (i ? "," : "") + principal.scope[i];
  }
  return s + ")";
}

}  // namespace fleetslam
