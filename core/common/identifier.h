// Identifiers that clients choose (vehicle, fleet, map and sensor ids).
#pragma once

#include <string>

#include "core/common/status.h"

namespace fleetslam {

inline constexpr std::size_t kMaxIdentifierLength = 64;

// OK if `id` matches [A-Za-z0-9._-]{1,64}; otherwise INVALID_ARGUMENT naming `field`.
Status ValidateIdentifier(const std::string& field, const std::string& id);

}  // namespace fleetslam
