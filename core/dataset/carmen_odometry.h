// Odometry for a CARMEN log made from its reference poses (core/dataset/carmen_reader.h) plus seeded drift,
// so that SLAM can be scored against the reference on the real scans.
//
// Motion between consecutive scans i, i+1: the relative pose T_i^-1 T_i+1 as the odometry motion model of
// Thrun et al., Probabilistic Robotics section 5.4: rotate rot1, drive trans (negative when the robot
// backed up), rotate rot2. The interval is cut into N = max(4, round(dt * rate_hz)) equal steps; the first
// quarter rotates, the middle half drives, the last quarter rotates. Within a phase the rate follows a
// raised cosine sin^2(pi tau) (starting and ending at zero: a gated EKF rejects steps), each step carrying
// the profile's mean over the step, so the noise-free samples integrate (zero-order hold) exactly to the
// reference pose of every scan.
// Each step k (stamp at its start; values hold until the next step) gives a WheelSpeed and an Imu:
//   speed     v_meas = (1 + s) v + n_v                     s: scale error, n_v ~ N(0, speed_noise)
//   gyro z    w_meas = w + b + n_w,  b' = b + n_b sqrt(T)  b: bias with a random walk
//   accel     a_x = (v_k - v_k-1) / T,  a_y = v w,  a_z = 9.81 (specific force on flat ground; the EKF's IMU
//             model, core/ekf/measurement_models.h), each + N(0, accel_noise); gyro x, y = 0
// The seed draws s (|s| uniform in [1 %, 2 %], random sign), b (|b| uniform in [0.2, 0.5] deg/s, random
// sign) and every noise sample from one std::mt19937; seed 0 is noise-free odometry.
//
// Times: a stamp earlier than what the motion since the previous scan needs at most 1.5 m/s and 3 rad/s
// (dt >= max(0.2 s, 2 |trans| / 1.5 m/s, 4 max(|rot1|, |rot2|) / 3 rad/s), mean rates; peaks are twice) is raised to that minimum
// (intel has 4 stamps that go backwards), so rates stay physical and within the API's limits. When fewer than
// 90 % of the consecutive stamps increase (csail's were written with 6 significant digits, 10^4 s steps), all
// are rebuilt from the first one with the same rule at 0.5 m/s and 0.5 rad/s.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/status.h"
#include "core/dataset/carmen_reader.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

struct CarmenOdometryOptions {
  uint32_t seed = 0;  // 0: noise-free
  double rate_hz = 20.0;
  double scale_error_min = 0.01, scale_error_max = 0.02;
  double gyro_bias_min_degps = 0.2, gyro_bias_max_degps = 0.5;
  double gyro_bias_walk_degps_per_sqrt_s = 0.002;
  double gyro_noise_degps = 0.1;
  double speed_noise_mps = 0.01;
  double accel_noise_mps2 = 0.05;
};

struct CarmenTiming {
  std::vector<int64_t> scan_stamps_ns;  // one per scan, strictly increasing, > 0
  int raised_stamps = 0;                // stamps moved forward
  bool rebuilt = false;                 // all stamps rebuilt from the motion
};

// INVALID_ARGUMENT when a stamp is not positive or the scans span more than 10^5 s.
StatusOr<CarmenTiming> CarmenScanTimes(const std::vector<CarmenScan>& scans);

struct CarmenOdometrySample {
  int64_t stamp_ns = 0;
  WheelSpeed wheel_speed;
  Imu imu;
};

struct CarmenOdometry {
  std::vector<CarmenOdometrySample> samples;  // time-ordered, from the first scan to the last
  double scale_error = 0.0;                   // drawn values (0 for seed 0)
  double gyro_bias_radps = 0.0;               // initial bias
};

// `stamps_ns` from CarmenScanTimes (same size as scans).
CarmenOdometry MakeCarmenOdometry(const std::vector<CarmenScan>& scans, const std::vector<int64_t>& stamps_ns,
                                  const CarmenOdometryOptions& options);

}  // namespace fleetslam
