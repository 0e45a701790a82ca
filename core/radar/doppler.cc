#include "core/radar/doppler.h"

#include <cmath>

namespace fleetslam {

DopplerObservation MakeDopplerObservation(const RadarDetection& d, const RadarMount& mount,
                                          double default_stddev_mps) {
  return MakeDopplerObservation(d, mount, mount.T_vehicle_sensor_2d(), default_stddev_mps);
}

DopplerObservation MakeDopplerObservation(const RadarDetection& d, const RadarMount& mount,
                                          const Rigid2d& T_vehicle_sensor, double default_stddev_mps) {
  const double cos_el = d.elevation_rad ? std::cos(*d.elevation_rad) : 1.0;
  DopplerObservation o;
  o.direction_vehicle = cos_el * (T_vehicle_sensor.rotation() *
                                  Eigen::Vector2d(std::cos(d.azimuth_rad), std::sin(d.azimuth_rad)));
  o.sensor_position_vehicle_m = T_vehicle_sensor.translation();
  o.range_rate_mps = d.range_rate_mps.value_or(0.0);
  o.stddev_mps = d.range_rate_rms_mps > 0.0 ? d.range_rate_rms_mps
                 : mount.range_rate_rms_mps > 0.0 ? mount.range_rate_rms_mps : default_stddev_mps;
  return o;
}

Eigen::Vector2d PointVelocityVehicle(const EgoVelocity& ego, const Eigen::Vector2d& position_vehicle_m) {
  // v_P = v_O + w x r_P (seed 003 eq. 3.13): v_P,x = v_O,x - w r_P,y; v_P,y = v_O,y + w r_P,x.
  return ego.velocity_vehicle_mps + ego.yaw_rate_radps * Eigen::Vector2d(-position_vehicle_m.y(), position_vehicle_m.x());
}

double PredictedStaticRangeRate(const DopplerObservation& obs, const EgoVelocity& ego) {
  return -PointVelocityVehicle(ego, obs.sensor_position_vehicle_m).dot(obs.direction_vehicle);  // eq. 4.14
}

Rigid2d MotionOver(const EgoVelocity& ego, double dt_s) {
  const double theta = ego.yaw_rate_radps * dt_s;
  const Eigen::Vector2d d = ego.velocity_vehicle_mps * dt_s;
  // V(theta) = [sin t / t, -(1 - cos t) / t; (1 - cos t) / t, sin t / t], with its series near t = 0.
  double a = 1.0 - theta * theta / 6.0, b = 0.5 * theta;
  if (std::abs(theta) > 1e-6) {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta;
  }
  return Rigid2d(Eigen::Vector2d(a * d.x() - b * d.y(), b * d.x() + a * d.y()), theta);
}

std::vector<uint8_t> ClassifyDynamicByOdometry(const std::vector<DopplerObservation>& observations,
                                               const EgoVelocity& odometry, double threshold_mps) {
  std::vector<uint8_t> dynamic(observations.size());
  for (size_t i = 0; i < observations.size(); ++i) {
    // Seed 000 eq. 1: |V_cluster - V_vehicle| > threshold -> dynamic, measured along the line of sight.
    dynamic[i] = std::abs(observations[i].range_rate_mps - PredictedStaticRangeRate(observations[i], odometry)) >
                 threshold_mps;
  }
  return dynamic;
}

}  // namespace fleetslam
