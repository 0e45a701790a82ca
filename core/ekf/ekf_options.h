// Options of the CTRA EKF (ctra_ekf.h), every default documented.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "core/ekf/ctra_model.h"
#include "core/geo/local_enu.h"

namespace fleetslam {

struct CtraEkfOptions {
  ctra::ProcessNoise process_noise;

  // Measurement noise (1 sigma).
  double wheel_speed_stddev_mps = 0.1;         // tachometer / wheel-speed sensor after scale calibration
  // With each wheel speed, the pseudo-measurement v_y = 0 (no side slip at a rear-axle vehicle origin, the
  // frame of nuScenes and of the radar front end's fallback model). Without it, wheel speed and IMU leave
  // v_y unobservable and GNSS cannot tell heading from course. 0 turns it off (origin not on the rear axle,
  // or a vehicle that slides).
  double zero_lateral_speed_stddev_mps = 0.1;
  double imu_accel_stddev_mps2 = 0.3;          // automotive MEMS accelerometer incl. vibration
  double imu_gyro_stddev_radps = 0.005;        // automotive MEMS gyro, ~0.3 deg/s
  double gnss_default_stddev_m = 3.0;          // when a fix reports no horizontal accuracy
  double radar_covariance_scale = 1.0;         // multiplies the front end's ego-velocity covariance
  // Whether the radar ego-velocity's yaw rate is fused while a gyro is (an IMU within the last second). The
  // Doppler yaw rate carries systematic errors of the radars' geometry and calibration that are not white
  // noise: fused beside a gyro, the filter takes them for the gyro's bias and gain. false: only the velocity
  // part is fused then (the marginal of the estimate), and the gyro alone gives the yaw rate. Set by the
  // trajectory builder from the rig (doppler_yaw_rate_min_radar_spread_m), not a configuration key.
  bool radar_yaw_rate_with_gyro = true;

  // Innovation gating: a measurement whose squared Mahalanobis innovation exceeds the chi-square quantile
  // for its dimension (1, 2, 3) is rejected as an outlier. Defaults: the 99.9 % quantiles.
  bool gate_innovations = true;
  std::array<double, 3> gate_chi2 = {10.83, 13.82, 16.27};
  // After this many consecutive rejections of one sensor kind the next message of that kind is applied
  // ungated, with the covariance first inflated by d^2 / gate: the filter, not the sensor, is then most
  // likely wrong (e.g. a manoeuvre beyond the process noise), and gating would otherwise lock the sensor
  // out for good. 0: never. The radar ego-velocity is not forced while wheel speed is being fused (within the
  // last second): a Doppler fit locked onto a large mover is consistently wrong while it is in view.
  int max_consecutive_gated = 20;

  // Velocity-only measurements (wheel speed, IMU, radar ego-velocity: nothing that observes x, y or heading)
  // correct the pose states only when this is true. With the position unobserved (GNSS is not fused in the
  // service), the filter's pose / velocity cross-covariance grows with time, and each velocity innovation
  // then moves the pose by metres at once, retroactively: at 30 m/s with Doppler yaw-rate and side-slip
  // noise, node-to-node lateral jumps of 1-2 m (highway, 2026-12-16). Zeroing the gain's pose rows (the
  // Joseph update stays valid for any gain) keeps the pose the integral of the filtered motion: smooth
  // odometry for scan matching, the live grid and the pose graph's relative-motion factors.
  bool velocity_corrects_pose = false;

  // Timing. Messages are applied in time order. One older than the latest applied stamp by at most
  // replay_window_s is inserted at its time and every later message is re-filtered; older ones are refused.
  double replay_window_s = 1.0;
  double history_s = 10.0;            // how far back EstimateAt() / RelativeMotion() reach (>= replay window)
  double max_predict_step_s = 0.01;   // longer gaps are integrated in sub-steps
  double max_extrapolation_s = 0.5;   // EstimateAt() / RelativeMotion() beyond the latest message

  // Prior at the first message (unless Initialize() is called): all states zero except g_w = 1. The
  // position and heading defaults make the world frame the vehicle's pose at the first message. To fuse
  // GNSS in ENU without calling Initialize() with an ENU pose, set initial_position_stddev_m to cover the
  // distance from the geodetic origin and initial_heading_stddev_rad to pi: the fixes then place the
  // vehicle and, once it moves, its heading (which converges from large errors only on fairly straight
  // driving, as an EKF linearised at a wrong heading does).
  double initial_position_stddev_m = 0.01;
  double initial_heading_stddev_rad = 0.01;
  double initial_speed_stddev_mps = 10.0;
  double initial_accel_stddev_mps2 = 2.0;
  double initial_yaw_rate_stddev_radps = 0.5;
  double initial_accel_bias_stddev_mps2 = 0.2;
  double initial_yaw_rate_bias_stddev_radps = 0.01;
  double initial_yaw_rate_gain_stddev = 0.02;

  // ENU origin for GNSS; unset: the first fix's position.
  std::optional<GeodeticPoint> geodetic_origin;

  bool IsValid(std::string* error) const;
};

}  // namespace fleetslam
