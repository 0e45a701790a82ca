// Test support (header-only, tests only): radar scans of a rig moving with a known velocity past known
// static points and moving targets, range rate from seed 003 eq. 4.14 plus Gaussian noise.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/common/math.h"
#include "core/radar/ego_velocity.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {
namespace testing {

inline RadarMount MakeMount(const std::string& id, double x_m, double y_m, double yaw_rad,
                            RadarModel model = RadarModel::kContinentalArs408) {
  RadarMount m;
  m.sensor_id = id;
  m.model = model;
  m.T_vehicle_sensor = Eigen::Translation3d(x_m, y_m, 0.5) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  m.azimuth_fov_rad = 2.0 * 60.0 * kPi / 180.0;
  m.min_range_m = 0.2;
  m.max_range_m = 250.0;
  m.cycle_time_s = 0.072;
  m.range_rms_m = 0.2;
  m.azimuth_rms_rad = 0.005;
  m.range_rate_rms_mps = 0.1;
  return m;
}

// The five radars of a nuScenes car (extrinsics rounded from calibrated_sensor.json).
inline SensorRig NuScenesLikeRig() {
  SensorRig rig;
  rig.radars = {MakeMount("front", 3.41, 0.0, 0.0), MakeMount("front_left", 2.42, 0.80, kPi / 2),
                MakeMount("front_right", 2.42, -0.80, -kPi / 2), MakeMount("back_left", -0.56, 0.63, kPi - 0.09),
                MakeMount("back_right", -0.56, -0.62, -kPi + 0.09)};
  return rig;
}

struct SimTarget {
  Eigen::Vector2d position_vehicle_m;
  Eigen::Vector2d velocity_vehicle_mps = Eigen::Vector2d::Zero();  // over ground
};

// One detection of `target` by `mount` (nullopt-like: returns false when outside the field of view).
inline bool Detect(const RadarMount& mount, const EgoVelocity& ego, const SimTarget& target, double noise_mps,
                   std::mt19937* rng, RadarDetection* out) {
  const Rigid2d T = mount.T_vehicle_sensor_2d();
  const Eigen::Vector2d p_s = T.inverse() * target.position_vehicle_m;
  const double range = p_s.norm(), azimuth = std::atan2(p_s.y(), p_s.x());
  if (range < mount.min_range_m || range > mount.max_range_m || std::abs(azimuth) > 0.5 * mount.azimuth_fov_rad) {
    return false;
  }
  const Eigen::Vector2d u_vehicle = T.rotation() * (p_s / range);
  const Eigen::Vector2d v_sensor = PointVelocityVehicle(ego, T.translation());
  std::normal_distribution<double> noise(0.0, noise_mps);
  out->range_m = range;
  out->azimuth_rad = azimuth;
  out->rcs_dbsm = 5.0;
  out->range_rate_mps = (target.velocity_vehicle_mps - v_sensor).dot(u_vehicle) + noise(*rng);
  return true;
}

// Static points scattered uniformly in a ring around the vehicle.
inline std::vector<SimTarget> RandomStaticPoints(int count, std::mt19937* rng) {
  std::uniform_real_distribution<double> r(4.0, 60.0), a(-kPi, kPi);
  std::vector<SimTarget> targets;
  for (int i = 0; i < count; ++i) {
    const double range = r(*rng), angle = a(*rng);
    targets.push_back({Eigen::Vector2d(range * std::cos(angle), range * std::sin(angle))});
  }
  return targets;
}

// Every mount's scan of every target it sees.
inline std::vector<RadarScan> Observe(const SensorRig& rig, const EgoVelocity& ego,
                                      const std::vector<SimTarget>& targets, double noise_mps, std::mt19937* rng) {
  std::vector<RadarScan> scans;
  for (const RadarMount& m : rig.radars) {
    RadarScan scan;
    scan.sensor_id = m.sensor_id;
    for (const SimTarget& t : targets) {
      RadarDetection d;
      if (Detect(m, ego, t, noise_mps, rng, &d)) scan.detections.push_back(d);
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace testing
}  // namespace fleetslam
