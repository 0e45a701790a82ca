#include "core/boundaries/line_kalman.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/common/option_checks.h"

namespace fleetslam {

bool LineKalmanOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("initial_sigma_a", initial_sigma_a)
      .Positive("initial_sigma_b", initial_sigma_b)
      .NonNegative("walk_sigma_a_per_sqrt_m", walk_sigma_a_per_sqrt_m)
      .NonNegative("walk_sigma_b_per_sqrt_m", walk_sigma_b_per_sqrt_m)
      .NonNegative("slope_reversion_m", slope_reversion_m)
      .ok();
}

LineKalman::LineKalman(const LineKalmanOptions& options, double a, double b) : options_(options), x_(a, b) {
  P_.setZero();
  P_(0, 0) = options.initial_sigma_a * options.initial_sigma_a;
  P_(1, 1) = options.initial_sigma_b * options.initial_sigma_b;
}

void LineKalman::Predict(double distance_m) {
  const double d = std::max(0.0, distance_m);
  if (options_.slope_reversion_m > 0.0) {
    const double f = std::exp(-d / options_.slope_reversion_m);
    x_(0) *= f;
    P_(0, 0) *= f * f;
    P_(0, 1) *= f;
    P_(1, 0) *= f;
  }
  P_(0, 0) += options_.walk_sigma_a_per_sqrt_m * options_.walk_sigma_a_per_sqrt_m * d;
  P_(1, 1) += options_.walk_sigma_b_per_sqrt_m * options_.walk_sigma_b_per_sqrt_m * d;
}

void LineKalman::Update(const std::vector<Eigen::Vector2d>& points, double sigma_d_m) {
  if (points.empty()) return;
  // Information form of the batch update: P+^-1 = P^-1 + H^T H / r, x+ = P+ (P^-1 x + H^T z / r).
  const double inv_r = 1.0 / (sigma_d_m * sigma_d_m);
  Eigen::Matrix2d info = P_.inverse();
  Eigen::Vector2d eta = info * x_;
  for (const auto& p : points) {
    const Eigen::Vector2d h(p.x(), 1.0);
    info += inv_r * h * h.transpose();
    eta += inv_r * h * p.y();
  }
  P_ = info.inverse();
  x_ = P_ * eta;
}

double LineKalman::SigmaAt(double s) const {
  const Eigen::Vector2d h(s, 1.0);
  return std::sqrt(std::max(0.0, h.dot(P_ * h)));
}

}  // namespace fleetslam
