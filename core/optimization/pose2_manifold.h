// The manifold of a planar pose stored as a Ceres parameter block [x_m, y_m, yaw_rad]: R^2 x S^1.
//
// Plus(x, delta) = [x_m + d0, y_m + d1, Wrap(yaw + d2)] keeps the yaw in [-pi, pi) while the solver's
// tangent-space step stays an ordinary vector (the Ceres pose_graph_2d example's AngleManifold, applied to
// the whole pose). Both Jacobians are the identity, since Wrap has derivative 1 wherever it is defined.
#pragma once

#include <ceres/manifold.h>

#include <cmath>

#include "core/common/math.h"

namespace fleetslam {

// Wraps an angle to [-pi, pi); works for double and ceres::Jet (floor is found by argument lookup).
template <typename T>
T WrapAngle(const T& angle_rad) {
  using std::floor;
  const T two_pi(2.0 * kPi);
  return angle_rad - two_pi * floor((angle_rad + T(kPi)) / two_pi);
}

class Pose2Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace fleetslam
