#include "core/ekf/measurement_models.h"

#include <algorithm>

#include <cmath>
#include <vector>

namespace fleetslam {
namespace ctra {
namespace {

Linearization Sized(int m) {
  Linearization l;
  l.residual = MeasurementVector::Zero(m);
  l.H = MeasurementJacobian::Zero(m, kDim);
  l.R = MeasurementCovariance::Zero(m, m);
  return l;
}

}  // namespace

Linearization WheelSpeedModel(const State& x, double speed_mps, double stddev_mps, double zero_lateral_stddev_mps) {
  const bool lateral = zero_lateral_stddev_mps > 0.0;
  Linearization l = Sized(lateral ? 2 : 1);
  l.residual(0) = speed_mps - x(kVx);
  l.H(0, kVx) = 1.0;
  l.R(0, 0) = stddev_mps * stddev_mps;
  if (lateral) {
    l.residual(1) = -x(kVy);
    l.H(1, kVy) = 1.0;
    l.R(1, 1) = zero_lateral_stddev_mps * zero_lateral_stddev_mps;
  }
  return l;
}

Linearization ImuModel(const State& x, const Eigen::Vector3d& accel_gyro, double accel_stddev_mps2,
                       double gyro_stddev_radps) {
  Linearization l = Sized(3);
  const int index[3] = {kAx, kAy, kW};
  for (int i = 0; i < 3; ++i) {
    l.residual(i) = accel_gyro(i) - x(index[i]);
    l.H(i, index[i]) = 1.0;
  }
  l.R.diagonal() << accel_stddev_mps2 * accel_stddev_mps2, accel_stddev_mps2 * accel_stddev_mps2,
      gyro_stddev_radps * gyro_stddev_radps;
  return l;
}

Linearization GnssModel(const State& x, const Eigen::Vector2d& antenna_world_m, double stddev_m,
                        const Eigen::Vector2d& antenna_vehicle_m) {
  Linearization l = Sized(2);
  const double c = std::cos(x(kTheta)), s = std::sin(x(kTheta));
  const Eigen::Vector2d lever(c * antenna_vehicle_m.x() - s * antenna_vehicle_m.y(),
                              s * antenna_vehicle_m.x() + c * antenna_vehicle_m.y());
  l.residual = antenna_world_m - (Eigen::Vector2d(x(kX), x(kY)) + lever);
  l.H(0, kX) = 1.0;
  l.H(1, kY) = 1.0;
  l.H(0, kTheta) = -lever.y();  // d/dtheta of R(theta) l = (-s lx - c ly, c lx - s ly)
  l.H(1, kTheta) = lever.x();
  l.R = MeasurementCovariance::Identity(2, 2) * stddev_m * stddev_m;
  return l;
}

Linearization RadarEgoVelocityModel(const State& x, const EgoVelocityEstimate& e, double covariance_scale,
                                    bool use_yaw_rate) {
  // Components the front end's model estimated: kFull (v_x, v_y, w), kNoSideSlip (v_x, w), kTranslationOnly
  // (v_x, v_y) in the order of EgoVelocityEstimate::covariance.
  std::vector<int> rows;
  switch (e.model) {
    case EgoMotionModel::kFull: rows = {0, 1, 2}; break;
    case EgoMotionModel::kNoSideSlip: rows = {0, 2}; break;
    case EgoMotionModel::kTranslationOnly: rows = {0, 1}; break;
  }
  if (!use_yaw_rate) rows.erase(std::remove(rows.begin(), rows.end(), 2), rows.end());
  const Eigen::Vector3d z(e.velocity.velocity_vehicle_mps.x(), e.velocity.velocity_vehicle_mps.y(),
                          e.velocity.yaw_rate_radps);
  const Eigen::Vector3d h(x(kVx), x(kVy), TrueYawRate(x));
  Linearization l = Sized(static_cast<int>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    const int r = rows[i];
    l.residual(static_cast<Eigen::Index>(i)) = z(r) - h(r);
    if (r == 0) l.H(static_cast<Eigen::Index>(i), kVx) = 1.0;
    if (r == 1) l.H(static_cast<Eigen::Index>(i), kVy) = 1.0;
    if (r == 2) {  // d(g w - b)/d(w, g, b)
      l.H(static_cast<Eigen::Index>(i), kW) = x(kGw);
      l.H(static_cast<Eigen::Index>(i), kGw) = x(kW);
      l.H(static_cast<Eigen::Index>(i), kBw) = -1.0;
    }
    for (size_t j = 0; j < rows.size(); ++j) {
      l.R(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = covariance_scale * e.covariance(r, rows[j]);
    }
  }
  return l;
}

}  // namespace ctra
}  // namespace fleetslam
