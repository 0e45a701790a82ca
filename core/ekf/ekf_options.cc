#include "core/ekf/ekf_options.h"

#include <cmath>

namespace fleetslam {

bool CtraEkfOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const ctra::ProcessNoise& q = process_noise;
  for (double v : {q.jerk_x_mps3, q.jerk_y_mps3, q.yaw_acceleration_radps2, q.accel_bias_mps2_per_sqrt_s,
                   q.yaw_rate_bias_radps_per_sqrt_s, q.yaw_rate_gain_per_sqrt_s, q.position_m_per_sqrt_s,
                   q.heading_rad_per_sqrt_s, q.velocity_mps_per_sqrt_s}) {
    if (!non_negative(v)) return fail("process_noise: every intensity must be finite and >= 0");
  }
  if (!positive(wheel_speed_stddev_mps)) return fail("wheel_speed_stddev_mps: must be > 0");
  if (!non_negative(zero_lateral_speed_stddev_mps)) return fail("zero_lateral_speed_stddev_mps: must be >= 0");
  if (!positive(imu_accel_stddev_mps2)) return fail("imu_accel_stddev_mps2: must be > 0");
  if (!positive(imu_gyro_stddev_radps)) return fail("imu_gyro_stddev_radps: must be > 0");
  if (!positive(gnss_default_stddev_m)) return fail("gnss_default_stddev_m: must be > 0");
  if (!positive(radar_covariance_scale)) return fail("radar_covariance_scale: must be > 0");
  for (double g : gate_chi2) {
    if (!positive(g)) return fail("gate_chi2: every quantile must be > 0");
  }
  if (max_consecutive_gated < 0) return fail("max_consecutive_gated: must be >= 0");
  if (!non_negative(replay_window_s)) return fail("replay_window_s: must be >= 0");
  if (!(history_s >= replay_window_s) || !std::isfinite(history_s)) return fail("history_s: must be >= replay_window_s");
  if (!positive(max_predict_step_s)) return fail("max_predict_step_s: must be > 0");
  if (!non_negative(max_extrapolation_s)) return fail("max_extrapolation_s: must be >= 0");
  for (double v : {initial_position_stddev_m, initial_heading_stddev_rad, initial_speed_stddev_mps,
                   initial_accel_stddev_mps2, initial_yaw_rate_stddev_radps, initial_accel_bias_stddev_mps2,
                   initial_yaw_rate_bias_stddev_radps, initial_yaw_rate_gain_stddev}) {
    if (!positive(v)) return fail("initial_*_stddev: every prior stddev must be > 0");
  }
  return true;
}

}  // namespace fleetslam
