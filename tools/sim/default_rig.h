// The simulator's default car rig: one long-range front radar (ARS 408 like) and four short-range corner
// radars (Delphi SRR like), as in seed 003. config/vehicles/demo-car.yaml describes the same rig (a test
// keeps them equal).
#pragma once

#include <string>

#include "core/sensor/rig.h"

namespace fleetslam::sim {

VehicleDescription DefaultCarRig(const std::string& vehicle_id);

}  // namespace fleetslam::sim
