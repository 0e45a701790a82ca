// The fleet simulator: vehicles driving closed paths through a static world, with a radar rig, wheel speed,
// IMU and GNSS, producing the same sensor messages a real vehicle streams, plus the ground truth.
//
// Built so far: the `demo-loop` scenario (a town block with buildings and poles, two cars). The radar model
// casts beams across each radar's field of view, keeps hits with a detection probability that falls with
// range and grazing incidence, caps detections per cycle, adds range / azimuth / range-rate noise and
// clutter, and assigns ARS 408 ambiguity / invalid states. Moving traffic, ghosts and the other scenarios of
// the simulator issue are not built yet.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/engine/engine_options.h"
#include "core/io/tum_trajectory.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"
#include "tools/sim/path.h"
#include "tools/sim/world.h"

namespace fleetslam::sim {

struct SimVehicle {
  VehicleDescription vehicle;
  Path path{Rigid2d()};
  double start_s_m = 0.0;
  double speed_mps = 10.0;
};

struct Scenario {
  std::string name;
  std::string description;
  World world;
  std::vector<SimVehicle> vehicles;
  double duration_s = 40.0;
  GeodeticOrigin origin;
};

struct ScenarioInfo {
  std::string name;
  std::string description;
};
std::vector<ScenarioInfo> ListScenarios();
StatusOr<Scenario> MakeScenario(const std::string& name);

struct SimRecord {
  std::string vehicle_id;
  SensorMessage message;
};

struct SimOutput {
  std::vector<SimRecord> records;  // in time order; seq per vehicle from 1
  std::map<std::string, std::vector<StampedPose2d>> truth;  // true vehicle poses at 100 Hz
};

// Deterministic for a given scenario and seed.
SimOutput Simulate(const Scenario& scenario, uint64_t seed);

}  // namespace fleetslam::sim
