// Doppler geometry of a radar rig on a rigid vehicle moving in the plane.
//
// A static target seen by a radar that moves with velocity v_s has range rate r_dot = -(v_s . u), u the unit
// line of sight (seed 003 eq. 4.14). The radar's velocity follows from the vehicle's by the rigid-body
// relation v_P = v_O + w x r_P (seed 003 eq. 3.13-3.15).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

// Planar velocity of the vehicle origin over ground, in the vehicle frame, and the yaw rate.
struct EgoVelocity {
  Eigen::Vector2d velocity_vehicle_mps = Eigen::Vector2d::Zero();
  double yaw_rate_radps = 0.0;
};

// One range-rate measurement with its geometry in the vehicle frame.
struct DopplerObservation {
  Eigen::Vector2d direction_vehicle = Eigen::Vector2d::UnitX();  // unit line of sight times cos(elevation)
  Eigen::Vector2d sensor_position_vehicle_m = Eigen::Vector2d::Zero();
  double range_rate_mps = 0.0;
  double stddev_mps = 0.1;
};

// `detection` must have a range rate. Its stddev is detection.range_rate_rms_mps, else the mount's, else
// `default_stddev_mps`.
DopplerObservation MakeDopplerObservation(const RadarDetection& detection, const RadarMount& mount,
                                          double default_stddev_mps);
// The same with the mount's planar pose precomputed (mount.T_vehicle_sensor_2d()), for per-scan loops.
DopplerObservation MakeDopplerObservation(const RadarDetection& detection, const RadarMount& mount,
                                          const Rigid2d& T_vehicle_sensor, double default_stddev_mps);

// Seed 003 eq. 3.14-3.15: velocity of the point `position_vehicle_m` of the rigid vehicle, vehicle frame.
Eigen::Vector2d PointVelocityVehicle(const EgoVelocity& ego, const Eigen::Vector2d& position_vehicle_m);
// Seed 003 eq. 4.14: range rate a static target would have.
double PredictedStaticRangeRate(const DopplerObservation& obs, const EgoVelocity& ego);
// Pose of the vehicle at t + dt in the vehicle frame at t for a constant `ego` velocity (the SE(2)
// exponential: an exact circular arc). Negative dt gives the pose dt earlier.
Rigid2d MotionOver(const EgoVelocity& ego, double dt_s);

// Seed 000 eq. 1 with the vehicle's motion from odometry: 1 (dynamic) where |r_dot - r_dot_static| exceeds
// `threshold_mps`, else 0 (static).
std::vector<uint8_t> ClassifyDynamicByOdometry(const std::vector<DopplerObservation>& observations,
                                               const EgoVelocity& odometry, double threshold_mps);

}  // namespace fleetslam
