// The simulated radar: one scan of one sensor at one instant (seed 003 sections 3.1.1 and 4.4).
//
// Extended surfaces (walls, the sides of moving boxes) are found by casting beams across the field of view;
// low structures (curbs, guardrail rails, fences) return detections without hiding what is behind them.
// Poles are point targets: detected at their true bearing whatever the beam spacing, unless hidden. Trees'
// crowns and bushes return weak, flickering detections from anywhere inside them. The probability of
// detection falls with range, with grazing incidence and with RCS. Each detection has range / azimuth /
// range-rate noise, a range rate of -(v_sensor - v_target) . u (seed 003 eq. 4.14 for static targets), and
// ARS 408 cluster states. On top: double-bounce ghosts at twice a strong target's range and range rate,
// clutter, and interference bursts from other radars with false range rates (seed 003 section 3.1.1). The
// sensor keeps at most its cycle's limit of detections (ARS 408: 250 clusters, Delphi SRR: 64, seed 003
// section 3.1.1), dropping the weakest.
#pragma once

#include <vector>

#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"
#include "core/transform/rigid2.h"
#include "tools/sim/random.h"
#include "tools/sim/world.h"

namespace fleetslam::sim {

// A moving road user at one instant: an oriented box.
struct MovingBox {
  Eigen::Vector2d corners_m[4];
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  // world frame
  double rcs_dbsm = 10.0;
};

// What a radar can see at one instant (world frame).
struct RadarView {
  const World* world = nullptr;  // the static objects near the sensor
  std::vector<MovingBox> movers;
};

// The most detections a sensor reports per cycle.
std::size_t MaxDetectionsPerCycle(RadarModel model);

RadarScan SimulateRadarScan(const RadarMount& mount, const Rigid2d& T_world_sensor,
                            const Eigen::Vector2d& v_sensor_world_mps, const RadarView& view, Random* random);

}  // namespace fleetslam::sim
