// Measurement models of the CTRA EKF (seed 003 eq. 4.9-4.10), linearised at the prior state: residual
// z - h(x), Jacobian H = dh/dx and noise covariance R. State layout and bias conventions: ctra_model.h.
//   wheel speed      h = v_x                                   (eq. 4.9 v_tacho,x)
//   zero side slip   h = v_y = 0                               (optional pseudo-measurement with wheel speed)
//   IMU              h = (a_x, a_y, w)                         (accelerometer and gyro readings; their biases
//                                                               and gain enter through the motion model, eq. 4.11)
//   GNSS             h = p + R(theta) l_antenna                (eq. 4.9 X_GPS, Y_GPS; ENU, antenna lever arm)
//   radar Doppler    h = (v_x, v_y, g_w w - b_w)               (front end's ego velocity; rows its model estimates)
// The IMU is taken at the vehicle origin, aligned with the vehicle frame, on flat ground (gravity along z only).
// GNSS: only the horizontal position is used.
#pragma once

#include <Eigen/Core>

#include "core/ekf/ctra_model.h"
#include "core/radar/ego_velocity.h"

namespace fleetslam {
namespace ctra {

inline constexpr int kMaxMeasurementDim = 3;
using MeasurementVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasurementDim, 1>;
using MeasurementJacobian = Eigen::Matrix<double, Eigen::Dynamic, kDim, 0, kMaxMeasurementDim, kDim>;
using MeasurementCovariance =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasurementDim, kMaxMeasurementDim>;

struct Linearization {
  MeasurementVector residual;
  MeasurementJacobian H;
  MeasurementCovariance R;
};

Linearization WheelSpeedModel(const State& x, double speed_mps, double stddev_mps, double zero_lateral_stddev_mps);
Linearization ImuModel(const State& x, const Eigen::Vector3d& accel_gyro, double accel_stddev_mps2,
                       double gyro_stddev_radps);
Linearization GnssModel(const State& x, const Eigen::Vector2d& antenna_world_m, double stddev_m,
                        const Eigen::Vector2d& antenna_vehicle_m);
// `covariance_scale` inflates the estimate's covariance (>= 1 when the front end is overconfident).
// use_yaw_rate false: the estimate's yaw rate is left out (its marginal over the velocity is fused).
Linearization RadarEgoVelocityModel(const State& x, const EgoVelocityEstimate& estimate, double covariance_scale,
                                    bool use_yaw_rate = true);

}  // namespace ctra
}  // namespace fleetslam
