// The simulator's rigs. The default car: one long-range front radar (ARS 408 like) and four short-range
// corner radars (Delphi SRR like); config/vehicles/demo-car.yaml describes the same rig (a test keeps them
// equal). The seed truck: seed 003's Scania test truck (section 3.1.1, Fig. 3.2), four Delphi SRRs covering
// both sides and the rear (up to 64 detections within 80 m over 150 degrees); the two front ones face the
// sides, so nothing straight ahead is seen.
#pragma once

#include <string>

#include "core/sensor/rig.h"

namespace fleetslam::sim {

VehicleDescription DefaultCarRig(const std::string& vehicle_id);
VehicleDescription SeedTruckRig(const std::string& vehicle_id);
// Seed 001 section 3.4's tilted-down planar lidar (SICK LMS-151 like) on a roof bar at the front, 1.9 m up,
// pitched down 20 degrees (the scan line meets the ground 5.2 m ahead), sensor id "tilted"; with
// `synthetic_scan`, its clouds also become synthetic 2D scans with the options of
// config/vehicles/demo-car-lidar.yaml (a test keeps them equal).
void AddTiltedLidar(bool synthetic_scan, VehicleDescription* vehicle);

}  // namespace fleetslam::sim
