// Turns one vehicle's ordered sensor messages into trajectory nodes and the rays to insert into its map.
// Single-threaded: the engine runs each vehicle's builder on one worker at a time.
//
// What it does today: dead reckoning from wheel speed and IMU yaw rate (core/odometry/dead_reckoning.h), and
// every radar detection inserted at the dead-reckoned pose. The radar front end (validity states, Doppler
// static/dynamic split), the EKF and scan matching are later capabilities that slot in here.
#pragma once

#include <cstdint>
#include <vector>

#include "core/io/tum_trajectory.h"
#include "core/mapping/ray_insertion.h"
#include "core/odometry/dead_reckoning.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

struct TrajectoryBuilderCounters {
  uint64_t scans = 0;
  uint64_t detections_inserted = 0;
  uint64_t wheel_speeds = 0;
  uint64_t imus = 0;
  uint64_t gnss_fixes = 0;
  uint64_t point_clouds = 0;  // accepted; 3D mapping is not built yet, so they are not inserted
};

class TrajectoryBuilder {
 public:
  explicit TrajectoryBuilder(const VehicleDescription& vehicle);

  // Applies one message (already validated); returns the rays a radar scan produces (empty otherwise).
  std::vector<Ray> AddMessage(const SensorMessage& message);

  // One node per radar scan, at the scan's time.
  const std::vector<StampedPose2d>& trajectory() const { return trajectory_; }
  // The latest pose: at the newest message time seen.
  StampedPose2d CurrentPose() const;
  const TrajectoryBuilderCounters& counters() const { return counters_; }
  double distance_travelled_m() const { return dead_reckoning_.distance_travelled_m(); }

 private:
  std::vector<Ray> AddRadarScan(int64_t stamp_ns, const RadarScan& scan);

  VehicleDescription vehicle_;
  DeadReckoning dead_reckoning_;
  std::vector<StampedPose2d> trajectory_;
  int64_t latest_stamp_ns_ = 0;
  TrajectoryBuilderCounters counters_;
};

}  // namespace fleetslam
