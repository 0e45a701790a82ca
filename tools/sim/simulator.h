// The fleet simulator: vehicles driving closed paths through a static world, with a radar rig, wheel speed,
// IMU and GNSS, producing the same sensor messages a real vehicle streams, plus the ground truth.
//
// The radar model casts beams across each radar's field of view against the static world and the moving road
// users, keeps hits with a detection probability that falls with range and grazing incidence (flat walls
// seen at a grazing angle return sparsely), caps detections per cycle, adds range / azimuth / range-rate
// noise, clutter, double-bounce ghosts at twice a strong target's range, and interference bursts with false
// range rates (seed 003 section 4.4), and assigns ARS 408 ambiguity / invalid states. Odometry has the error
// types of seed 003 (wheel scale, yaw-rate bias and gain, noise); GNSS runs at 1 Hz with metres of error and
// dropouts. Scenarios: `fleetslam sim --list`.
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

// Another road user (car, truck, pedestrian) moving along its own path; an oriented box to the radars.
struct Mover {
  std::string kind;
  Path path{Rigid2d()};
  double start_s_m = 0.0;
  double speed_mps = 0.0;
  double length_m = 4.5;
  double width_m = 1.8;
  double rcs_dbsm = 10.0;
  PathPoint At(double t_s) const { return path.At(start_s_m + speed_mps * t_s); }
};

// A road: a centreline path with a width; its edges are the true road boundaries.
struct Road {
  Path centreline{Rigid2d()};
  double width_m = 7.0;
  bool closed = false;  // a loop: the edges join up
};

struct Scenario {
  std::string name;
  std::string description;
  World world;
  std::vector<Road> roads;
  std::vector<Mover> movers;
  std::vector<SimVehicle> vehicles;
  double duration_s = 40.0;
  GeodeticOrigin origin;
  bool gnss = true;                     // false: no GNSS messages at all
  std::vector<std::pair<double, double>> gnss_dropouts_s;  // [from, to) windows without fixes
};

// The left (+1) or right (-1) edge of a road as a polyline, sampled every `step_m`.
std::vector<Eigen::Vector2d> RoadEdge(const Road& road, int side, double step_m);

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
  std::vector<std::vector<StampedPose2d>> mover_tracks;     // true poses of each mover at 10 Hz
};

// Deterministic for a given scenario and seed.
SimOutput Simulate(const Scenario& scenario, uint64_t seed);

}  // namespace fleetslam::sim
