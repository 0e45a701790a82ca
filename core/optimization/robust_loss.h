// Per-factor robust loss (M-estimator) for pose-graph factors: a GNSS fix or a wrong loop closure must not
// drag the whole graph. Scales are in units of the whitened residual (sigmas), since every factor's residual
// is multiplied by its square-root information first.
#pragma once

#include <memory>
#include <string>

namespace ceres {
class LossFunction;  // <ceres/loss_function.h>: included by the solvers, not by every options header
}  // namespace ceres

namespace fleetslam {

struct RobustLossOptions {
  enum class Kind { kNone, kHuber, kCauchy };
  Kind kind = Kind::kNone;
  // rho(s) is quadratic for sqrt(s) below `scale_sigma` (Huber) or has its knee there (Cauchy).
  double scale_sigma = 1.0;

  static RobustLossOptions None() { return {}; }
  static RobustLossOptions Huber(double scale_sigma) { return {Kind::kHuber, scale_sigma}; }
  static RobustLossOptions Cauchy(double scale_sigma) { return {Kind::kCauchy, scale_sigma}; }

  // False with an explanation in *error when the scale is not a positive finite number.
  bool IsValid(std::string* error) const;
};

// A new loss function for one residual block; nullptr means the plain squared loss (Ceres' convention).
std::unique_ptr<ceres::LossFunction> MakeLossFunction(const RobustLossOptions& options);

}  // namespace fleetslam
