#include "core/optimization/pose2_manifold.h"

namespace fleetslam {
namespace {

void SetIdentity3(double* jacobian) {
  for (int i = 0; i < 9; ++i) jacobian[i] = (i % 4 == 0) ? 1.0 : 0.0;
}

}  // namespace

bool Pose2Manifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  x_plus_delta[0] = x[0] + delta[0];
  x_plus_delta[1] = x[1] + delta[1];
  x_plus_delta[2] = WrapAngle(x[2] + delta[2]);
  return true;
}

bool Pose2Manifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  SetIdentity3(jacobian);
  return true;
}

bool Pose2Manifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  y_minus_x[0] = y[0] - x[0];
  y_minus_x[1] = y[1] - x[1];
  y_minus_x[2] = WrapAngle(y[2] - x[2]);
  return true;
}

bool Pose2Manifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  SetIdentity3(jacobian);
  return true;
}

}  // namespace fleetslam
