// The simulated tilted-down planar lidar of seed 001 section 3.4 (a SICK LMS-151 mounted upper front, tilted
// down, sweeping the scene as the car moves): one sweep of beams over the sensor's x-y plane at one instant,
// cast against a 3D version of the 2D world: the ground plane z = 0, every wall a vertical face and every pole
// a vertical cylinder with a height by kind (ObjectHeightM), the moving road users 1.6 m high boxes.
// Vegetation is not seen (its crowns are not modelled in 3D). Points are in the sensor frame.
#pragma once

#include <vector>

#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"
#include "core/transform/rigid2.h"
#include "tools/sim/radar_model.h"
#include "tools/sim/random.h"
#include "tools/sim/world.h"

namespace fleetslam::sim {

struct LidarModel {
  int beams = 271;                 // LMS-151: 270 degrees; 1 degree steps here (it has 0.5), to keep logs small
  double fov_rad = 270.0 * 3.14159265358979323846 / 180.0;
  double range_noise_m = 0.02;     // 1-sigma (LMS-151 datasheet: +-30 mm systematic, 12 mm statistical)
  double period_s = 0.04;          // 25 Hz (the LMS-151 runs at 50 Hz; half keeps the logs small)
};

// The vertical extent of an object of `kind` above the ground: [bottom, top] metres. Guardrail rails hang
// 0.5-0.8 m up; curbs are 0.12 m; buildings 8 m.
struct HeightBand {
  double bottom_m = 0.0;
  double top_m = 0.0;
};
HeightBand ObjectHeightM(ObjectKind kind);

// One sweep of `mount` on a vehicle at T_world_vehicle (on flat ground), against the static `world` and the
// moving boxes; beams beyond the mount's max_range_m return nothing.
PointCloud SimulateLidarSweep(const PointCloudMount& mount, const LidarModel& model, const Rigid2d& T_world_vehicle,
                              const World& world, const std::vector<MovingBox>& movers, Random* random);

}  // namespace fleetslam::sim
