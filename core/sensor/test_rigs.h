// Rigs used by several tests.
#pragma once

#include "core/common/math.h"
#include "core/sensor/rig.h"

namespace fleetslam::testing {

inline RadarMount FrontRadar() {
  RadarMount m;
  m.sensor_id = "front";
  m.model = RadarModel::kContinentalArs408;
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(3.6, 0.0, 0.5);
  m.azimuth_fov_rad = 120.0 * kPi / 180.0;
  m.min_range_m = 0.2;
  m.max_range_m = 250.0;
  m.cycle_time_s = 0.072;
  m.range_rms_m = 0.3;
  return m;
}

inline VehicleDescription TestVehicle(const std::string& id = "car-1") {
  VehicleDescription v;
  v.vehicle_id = id;
  v.rig.radars.push_back(FrontRadar());
  return v;
}

}  // namespace fleetslam::testing
