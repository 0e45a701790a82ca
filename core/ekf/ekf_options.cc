#include "core/ekf/ekf_options.h"

#include <string>

#include "core/common/option_checks.h"

namespace fleetslam {

bool CtraEkfOptions::IsValid(std::string* error) const {
  const ctra::ProcessNoise& q = process_noise;
  OptionChecks checks(error);
  checks.NonNegative("process_noise.jerk_x_mps3", q.jerk_x_mps3)
      .NonNegative("process_noise.jerk_y_mps3", q.jerk_y_mps3)
      .NonNegative("process_noise.yaw_acceleration_radps2", q.yaw_acceleration_radps2)
      .NonNegative("process_noise.accel_bias_mps2_per_sqrt_s", q.accel_bias_mps2_per_sqrt_s)
      .NonNegative("process_noise.yaw_rate_bias_radps_per_sqrt_s", q.yaw_rate_bias_radps_per_sqrt_s)
      .NonNegative("process_noise.yaw_rate_gain_per_sqrt_s", q.yaw_rate_gain_per_sqrt_s)
      .NonNegative("process_noise.position_m_per_sqrt_s", q.position_m_per_sqrt_s)
      .NonNegative("process_noise.heading_rad_per_sqrt_s", q.heading_rad_per_sqrt_s)
      .NonNegative("process_noise.velocity_mps_per_sqrt_s", q.velocity_mps_per_sqrt_s)
      .Positive("wheel_speed_stddev_mps", wheel_speed_stddev_mps)
      .NonNegative("zero_lateral_speed_stddev_mps", zero_lateral_speed_stddev_mps)
      .Positive("imu_accel_stddev_mps2", imu_accel_stddev_mps2)
      .Positive("imu_gyro_stddev_radps", imu_gyro_stddev_radps)
      .Positive("gnss_default_stddev_m", gnss_default_stddev_m)
      .Positive("radar_covariance_scale", radar_covariance_scale);
  for (std::size_t i = 0; i < gate_chi2.size(); ++i) {
    checks.Positive("gate_chi2[" + std::to_string(i) + "]", gate_chi2[i]);
  }
  checks.AtLeast("max_consecutive_gated", max_consecutive_gated, 0)
      .NonNegative("replay_window_s", replay_window_s)
      .AtLeast("history_s", history_s, "replay_window_s", replay_window_s)
      .Positive("max_predict_step_s", max_predict_step_s)
      .NonNegative("max_extrapolation_s", max_extrapolation_s)
      .Positive("initial_position_stddev_m", initial_position_stddev_m)
      .Positive("initial_heading_stddev_rad", initial_heading_stddev_rad)
      .Positive("initial_speed_stddev_mps", initial_speed_stddev_mps)
      .Positive("initial_accel_stddev_mps2", initial_accel_stddev_mps2)
      .Positive("initial_yaw_rate_stddev_radps", initial_yaw_rate_stddev_radps)
      .Positive("initial_accel_bias_stddev_mps2", initial_accel_bias_stddev_mps2)
      .Positive("initial_yaw_rate_bias_stddev_radps", initial_yaw_rate_bias_stddev_radps)
      .Positive("initial_yaw_rate_gain_stddev", initial_yaw_rate_gain_stddev);
  if (geodetic_origin) checks.Member("geodetic_origin", *geodetic_origin);
  return checks.ok();
}

}  // namespace fleetslam
