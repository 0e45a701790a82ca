// How the CLI prints collision warnings (`merged-view`, `warnings`).
#pragma once

#include <cstdint>
#include <string>

#include "fleetslam/v1/map.pb.h"

namespace fleetslam::cli {

const char* WarningLevelLabel(v1::WarningLevel level);  // "WARNING", "caution", "none"
// "truck" for a vehicle of the fleet (object 0), "truck #4" for the truck's track 4.
std::string ObjectLabel(const std::string& source_vehicle_id, uint64_t object_id);
// "WARNING truck #4        gap 23.1 m, TTC 1.84 s, safe gap 30.2 m, closing 12.5 m/s, occluded from the ego"
std::string WarningLine(const v1::CollisionWarning& warning);

}  // namespace fleetslam::cli
