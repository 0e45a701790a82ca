// The 12-state CTRA motion model of seed 003 section 4.3 (Table 4.1, eq. 4.11) and its Jacobian.
//
// State (Table 4.1), world frame ENU / vehicle frame ISO 8855:
//   0 X, 1 Y (m, world), 2 heading theta (rad), 3 v_x, 4 v_y (m/s, vehicle frame), 5 a_x, 6 a_y (m/s^2, as
//   an unbiased-scale accelerometer reads them: specific force), 7 w (rad/s, as the gyro reads it),
//   8 b_ax, 9 b_ay (m/s^2), 10 b_w (rad/s) biases, 11 g_w yaw-rate gain.
// True kinematics (eq. 4.11): acceleration a - b_a, yaw rate g_w * w - b_w.
// Discrete model over T (eq. 4.11, with two deliberate changes):
//   p'     = p + T R(theta) v + T^2/2 R(theta) (a - b_a)      [eq. 4.11 keeps only v_x; v_y is a state, so kept]
//   theta' = theta + T (g_w w - b_w)
//   v'     = v + T ((a - b_a) - w_t x v),  w_t = g_w w - b_w  [eq. 4.11 drops -w_t x v: the body-frame velocity of
//            a turning vehicle whose accelerometer reads the centripetal a_y = w v_x must not integrate a phantom
//            lateral speed (seed 003 eq. 3.13 applied to the velocity)]
//   a, w, b, g constant (random walks in the process noise, eq. 4.13).
#pragma once

#include <Eigen/Core>

namespace fleetslam {
namespace ctra {

enum Index : int { kX = 0, kY, kTheta, kVx, kVy, kAx, kAy, kW, kBax, kBay, kBw, kGw, kDim };

using State = Eigen::Matrix<double, kDim, 1>;
using Covariance = Eigen::Matrix<double, kDim, kDim>;
using Jacobian = Eigen::Matrix<double, kDim, kDim>;

// Yaw rate of the vehicle: g_w * w - b_w.
inline double TrueYawRate(const State& x) { return x(kGw) * x(kW) - x(kBw); }

// x(t + dt) for one step; dt should stay short (the filter sub-steps long gaps).
State Predict(const State& x, double dt_s);
// d Predict / d x at x.
Jacobian PredictJacobian(const State& x, double dt_s);

// Continuous white-noise intensities (per second) of the random walks, eq. 4.13, plus small model noise on
// position, heading and velocity.
struct ProcessNoise {
  double jerk_x_mps3 = 2.0;          // a_x random walk
  double jerk_y_mps3 = 2.0;          // a_y random walk
  double yaw_acceleration_radps2 = 0.5;
  double accel_bias_mps2_per_sqrt_s = 0.002;
  double yaw_rate_bias_radps_per_sqrt_s = 1e-4;
  double yaw_rate_gain_per_sqrt_s = 1e-4;
  double position_m_per_sqrt_s = 0.02;
  double heading_rad_per_sqrt_s = 0.001;
  double velocity_mps_per_sqrt_s = 0.05;
};

// Discrete process noise over dt (diagonal, intensity * dt).
Covariance ProcessNoiseCovariance(const ProcessNoise& q, double dt_s);

}  // namespace ctra
}  // namespace fleetslam
