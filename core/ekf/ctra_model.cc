#include "core/ekf/ctra_model.h"

#include <cmath>

namespace fleetslam {
namespace ctra {

State Predict(const State& x, double T) {
  const double c = std::cos(x(kTheta)), s = std::sin(x(kTheta));
  const double ax = x(kAx) - x(kBax), ay = x(kAy) - x(kBay), wt = TrueYawRate(x);
  const double vx = x(kVx), vy = x(kVy), h = 0.5 * T * T;
  State y = x;
  y(kX) += T * (c * vx - s * vy) + h * (c * ax - s * ay);
  y(kY) += T * (s * vx + c * vy) + h * (s * ax + c * ay);
  y(kTheta) += T * wt;
  y(kVx) += T * (ax + wt * vy);
  y(kVy) += T * (ay - wt * vx);
  return y;
}

Jacobian PredictJacobian(const State& x, double T) {
  const double c = std::cos(x(kTheta)), s = std::sin(x(kTheta));
  const double ax = x(kAx) - x(kBax), ay = x(kAy) - x(kBay), wt = TrueYawRate(x);
  const double vx = x(kVx), vy = x(kVy), h = 0.5 * T * T, g = x(kGw), w = x(kW);
  Jacobian F = Jacobian::Identity();
  // X row.
  F(kX, kTheta) = T * (-s * vx - c * vy) + h * (-s * ax - c * ay);
  F(kX, kVx) = T * c;
  F(kX, kVy) = -T * s;
  F(kX, kAx) = h * c;
  F(kX, kAy) = -h * s;
  F(kX, kBax) = -h * c;
  F(kX, kBay) = h * s;
  // Y row.
  F(kY, kTheta) = T * (c * vx - s * vy) + h * (c * ax - s * ay);
  F(kY, kVx) = T * s;
  F(kY, kVy) = T * c;
  F(kY, kAx) = h * s;
  F(kY, kAy) = h * c;
  F(kY, kBax) = -h * s;
  F(kY, kBay) = -h * c;
  // Heading: theta + T (g w - b).
  F(kTheta, kW) = T * g;
  F(kTheta, kGw) = T * w;
  F(kTheta, kBw) = -T;
  // v_x + T (a_x - b_ax + w_t v_y).
  F(kVx, kVy) = T * wt;
  F(kVx, kAx) = T;
  F(kVx, kBax) = -T;
  F(kVx, kW) = T * g * vy;
  F(kVx, kGw) = T * w * vy;
  F(kVx, kBw) = -T * vy;
  // v_y + T (a_y - b_ay - w_t v_x).
  F(kVy, kVx) = -T * wt;
  F(kVy, kAy) = T;
  F(kVy, kBay) = -T;
  F(kVy, kW) = -T * g * vx;
  F(kVy, kGw) = -T * w * vx;
  F(kVy, kBw) = T * vx;
  return F;
}

Covariance ProcessNoiseCovariance(const ProcessNoise& q, double dt_s) {
  auto sq = [](double v) { return v * v; };
  State d = State::Zero();
  d(kX) = d(kY) = sq(q.position_m_per_sqrt_s);
  d(kTheta) = sq(q.heading_rad_per_sqrt_s);
  d(kVx) = d(kVy) = sq(q.velocity_mps_per_sqrt_s);
  d(kAx) = sq(q.jerk_x_mps3);
  d(kAy) = sq(q.jerk_y_mps3);
  d(kW) = sq(q.yaw_acceleration_radps2);
  d(kBax) = d(kBay) = sq(q.accel_bias_mps2_per_sqrt_s);
  d(kBw) = sq(q.yaw_rate_bias_radps_per_sqrt_s);
  d(kGw) = sq(q.yaw_rate_gain_per_sqrt_s);
  return (d * dt_s).asDiagonal();
}

}  // namespace ctra
}  // namespace fleetslam
