// Identifiers that clients choose (vehicle, fleet, map and sensor ids).
#pragma once

#include <string>

#include "core/common/status.h"

namespace fleetslam {

inline constexpr std::size_t kMaxIdentifierLength = 64;

// The characters an identifier may hold: [A-Za-z0-9._-] (ASCII, whatever the locale).
bool IsIdentifierCharacter(char c);

// OK if `id` matches [A-Za-z0-9._-]{1,64}; otherwise INVALID_ARGUMENT naming `field`.
Status ValidateIdentifier(const std::string& field, const std::string& id);

// `text` made into an identifier, for ids built from outside names (a dataset's scene or log name): every
// character outside [A-Za-z0-9._-] replaced by '-', then cut to kMaxIdentifierLength. Valid unless `text` is
// empty.
std::string SanitizeIdentifier(const std::string& text);

}  // namespace fleetslam
