// The ground truth of a CARMEN log's fleet (client/dataset/carmen_log.h, CarmenFleetOptions) as a truth file
// in the simulator's format (tools/sim/truth.h, docs/simulator.md), which sim::ReadTruth and `fleetslam eval`
// read. It holds only what a real log gives; no world (walls, poles, roads: CARMEN logs have no true map):
//   {"scenario": "carmen-<name>", "seed": S, "duration_s": D,
//    "vehicles": {"<id>": {"poses": [[stamp_ns, x_m, y_m, yaw_rad], ...], "gnss": false,
//                          "length_m": 0.6, "width_m": 0.5, "center_offset_m": 0}},
//    "relative_poses": [{"vehicle_a", "vehicle_b", "poses": [[stamp_ns, x_m, y_m, yaw_rad], ...]}, ...]}
// Poses are each vehicle's reference poses at its re-timed scan stamps, all in the CARMEN reference frame
// (whatever frames the log's header truth is in). relative_poses has every pair a < b (vehicle-id order):
// T_a_b = b's pose in a's vehicle frame, at a's scan stamps within b's time span, b's reference interpolated
// there (linear in position, shortest arc in yaw). The body is a Pioneer-class robot's box.
#pragma once

#include <string>
#include <vector>

#include "client/dataset/carmen_log.h"
#include "core/io/tum_trajectory.h"

namespace fleetslam {

inline constexpr double kCarmenRobotLengthM = 0.6, kCarmenRobotWidthM = 0.5;

struct CarmenRelativePoses {
  std::string vehicle_a, vehicle_b;
  std::vector<StampedPose2d> T_a_b;
};

// A vehicle's reference poses as stamped poses (CARMEN frame).
std::vector<StampedPose2d> CarmenReferenceTrajectory(const CarmenVehicleConversion& vehicle);

// T_a_b for every pair of the conversion's vehicles, as described above.
std::vector<CarmenRelativePoses> CarmenRelativePoseTracks(const CarmenConversion& conversion);

// The truth file's text. `scenario` is "carmen-<name>", `seed` the odometry seed.
std::string FormatCarmenTruth(const CarmenConversion& conversion, const std::string& scenario, uint64_t seed);

}  // namespace fleetslam
