// The fleet simulator: vehicles driving paths through a static world among other road users, with a radar
// rig, wheel speed, IMU and GNSS, producing the same sensor messages a real vehicle streams, plus the truth.
//
// The radar model (radar_model.h) casts beams across each radar's field of view against the static world,
// the other road users and the other simulated vehicles; odometry has the error types of seed 003 section
// 3.1.1 / 4.3 (wheel scale, yaw-rate bias and gain, noise); GNSS runs at 1 Hz with metres of error, dropout
// windows, and can be off per vehicle. Scenarios: `fleetslam sim --list`, docs/simulator.md.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/geo/local_enu.h"
#include "core/io/tum_trajectory.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"
#include "tools/sim/path.h"
#include "tools/sim/speed_profile.h"
#include "tools/sim/world.h"

namespace fleetslam::sim {

struct SimVehicle {
  VehicleDescription vehicle;
  Path path{Rigid2d()};
  double start_s_m = 0.0;
  double speed_mps = 10.0;                 // used when there is no profile
  std::optional<SpeedProfile> profile;     // speed over time (slowing for bends, stopping)
  bool gnss = true;                        // false: this vehicle has no GNSS fix at all
  // The body as the other vehicles' radars see it: a box `length_m` x `width_m` whose centre is
  // `center_offset_m` ahead of the vehicle frame's origin (the rear axle).
  double length_m = 4.6;
  double width_m = 1.8;
  double center_offset_m = 1.4;
  double rcs_dbsm = 10.0;

  double DistanceAt(double t_s) const { return start_s_m + (profile ? profile->DistanceAt(t_s) : speed_mps * t_s); }
  double SpeedAt(double t_s) const { return profile ? profile->SpeedAt(t_s) : speed_mps; }
  double AccelerationAt(double t_s) const { return profile ? profile->AccelerationAt(t_s) : 0.0; }
  PathPoint At(double t_s) const { return path.At(DistanceAt(t_s)); }
};

// Another road user (car, truck, bus, cyclist, pedestrian) moving along its own path; an oriented box to
// the radars, centred `center_offset_m` ahead of its path point.
struct Mover {
  std::string kind;
  Path path{Rigid2d()};
  double start_s_m = 0.0;
  double speed_mps = 0.0;
  double length_m = 4.5;
  double width_m = 1.8;
  double rcs_dbsm = 10.0;
  std::optional<SpeedProfile> profile;
  double center_offset_m = 0.0;

  double DistanceAt(double t_s) const { return start_s_m + (profile ? profile->DistanceAt(t_s) : speed_mps * t_s); }
  double SpeedAt(double t_s) const { return profile ? profile->SpeedAt(t_s) : speed_mps; }
  PathPoint At(double t_s) const { return path.At(DistanceAt(t_s)); }
};

// Another vehicle of the scenario as a road user (kind "vehicle:<id>") driving its path and speed.
Mover AsMover(const SimVehicle& vehicle);

// A road: a centreline path with a width (edge to edge of the drivable surface). Its carriageway edges, and
// its physical boundaries (the edges moved out by the setbacks below), are cut where they run across another
// road (junctions, roundabout entries). Left (+1) and right (-1) are as seen driving along the centreline.
struct Road {
  Path centreline{Rigid2d()};
  double width_m = 7.0;
  bool closed = false;  // a loop: the edges join up
  std::string name;
  // How far beyond the carriageway edge the line that bounds the road for a radar runs (guardrail face,
  // curb, delineator line); 0 where curbs sit at the edge. The truth's road_boundaries lie there.
  double boundary_setback_left_m = 0.0, boundary_setback_right_m = 0.0;
  double BoundarySetback(int side) const { return side > 0 ? boundary_setback_left_m : boundary_setback_right_m; }
};

struct Scenario {
  std::string name;
  std::string description;
  World world;
  std::vector<Road> roads;
  std::vector<Mover> movers;
  std::vector<SimVehicle> vehicles;
  double duration_s = 40.0;
  GeodeticPoint origin;                 // WGS84 point at the world frame's origin (local ENU)
  bool gnss = true;                     // false: no GNSS messages at all
  std::vector<std::pair<double, double>> gnss_dropouts_s;  // [from, to) windows without fixes
};

// The left (+1) or right (-1) edge of a road as a polyline, sampled every `step_m` (not cut at junctions).
std::vector<Eigen::Vector2d> RoadEdge(const Road& road, int side, double step_m);

struct ScenarioInfo {
  std::string name;
  std::string description;
  std::string parameters;  // what NAME:key=value,... accepts ("" if nothing beyond the common keys)
};
std::vector<ScenarioInfo> ListScenarios();
// `spec` is NAME or NAME:key=value[,key=value...]. Every scenario accepts only=VEHICLE (simulate and log
// only that vehicle, the others still drive as road users: one log per vehicle for a fleet of clients);
// urban-loop accepts vehicles=N. Unknown names and keys are errors.
StatusOr<Scenario> MakeScenario(const std::string& spec);

struct SimRecord {
  std::string vehicle_id;
  SensorMessage message;
};

struct MoverTrack {
  std::string kind;
  double length_m = 0.0;
  double width_m = 0.0;
  std::vector<StampedPose2d> poses;  // 10 Hz; the box centre is center_offset ahead of each pose
  std::vector<double> speeds_mps;
  double center_offset_m = 0.0;
};

struct SimOutput {
  std::vector<SimRecord> records;  // in time order; seq per vehicle from 1
  std::map<std::string, std::vector<StampedPose2d>> truth;  // true vehicle poses at 100 Hz
  std::vector<std::vector<StampedPose2d>> mover_tracks;     // true poses of each mover at 10 Hz
  std::vector<MoverTrack> movers;                           // the same with kind, size and speed
};

// Deterministic for a given scenario and seed.
SimOutput Simulate(const Scenario& scenario, uint64_t seed);

}  // namespace fleetslam::sim
