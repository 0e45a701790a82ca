// Map-merging accuracy: the error of an estimated inter-vehicle relative pose against the true one, as seed
// 001 Table 1 reports it (translation error in metres, orientation error in degrees).
#pragma once

#include <cmath>

#include "core/common/math.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct RelativePoseError {
  double translation_m = 0.0;
  double orientation_deg = 0.0;
};

// `T_a_b` estimated vs true: the error of T_true^-1 * T_estimated.
inline RelativePoseError EvaluateRelativePose(const Rigid2d& estimated_T_a_b, const Rigid2d& true_T_a_b) {
  const Rigid2d e = true_T_a_b.inverse() * estimated_T_a_b;
  return {e.translation().norm(), std::abs(e.yaw_rad()) * 180.0 / kPi};
}

}  // namespace fleetslam
