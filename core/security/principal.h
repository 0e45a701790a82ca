// Who calls the server (docs/security.md): a named principal with a role and a scope, as the tokens file
// (token_store.h) or the transport (a mutual-TLS certificate, or plain text with no tokens file) says.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace fleetslam {

enum class Role {
  kVehicle,   // registers and streams only its own vehicle ids (scope: id prefixes) and reads their poses
  kViewer,    // queries only, of the maps in its scope ("*": every map)
  kOperator,  // everything: save / load state, final optimisation, finishing trajectories, every query
};

// "vehicle", "viewer", "operator".
const char* RoleName(Role role);
std::optional<Role> ParseRole(const std::string& name);

// A viewer's scope entry for every map.
inline constexpr char kAllMaps[] = "*";

struct Principal {
  std::string name;
  Role role = Role::kViewer;
  // vehicle: vehicle-id prefixes; viewer: map ids or kAllMaps; operator: empty.
  std::vector<std::string> scope;
  // How the caller proved it: "token", "certificate" or "insecure" (plain text without a tokens file).
  std::string authenticated_by;
};

// "name (role vehicle, scope car-a,car-b)" for log lines and refusals.
std::string Describe(const Principal& principal);

}  // namespace fleetslam
