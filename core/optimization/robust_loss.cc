#include "core/optimization/robust_loss.h"

#include <ceres/loss_function.h>

#include <cmath>

namespace fleetslam {

bool RobustLossOptions::IsValid(std::string* error) const {
  if (kind != Kind::kNone && !(std::isfinite(scale_sigma) && scale_sigma > 0.0)) {
    if (error != nullptr) {
      *error = "scale_sigma: must be a positive finite number, got " + std::to_string(scale_sigma);
    }
    return false;
  }
  return true;
}

std::unique_ptr<ceres::LossFunction> MakeLossFunction(const RobustLossOptions& options) {
  switch (options.kind) {
    case RobustLossOptions::Kind::kNone: return nullptr;
    case RobustLossOptions::Kind::kHuber: return std::make_unique<ceres::HuberLoss>(options.scale_sigma);
    case RobustLossOptions::Kind::kCauchy: return std::make_unique<ceres::CauchyLoss>(options.scale_sigma);
  }
  return nullptr;
}

}  // namespace fleetslam
