// Kalman tracking of one boundary's line parameters (seed 002 section 4.4, eq. 19-21).
//
// State x = (a, b): the boundary as d = a s + b in the path frame of core/boundaries/path_frame.h (s along
// the vehicle's path from the vehicle, d to the left of it), so b is the lateral distance at the vehicle and
// a the boundary's direction relative to the path. Motion model: x_t = F x_t-1 + w, w ~ N(0, Q), with Q
// growing with the distance driven (the path frame moves with the vehicle). Seed 002 uses a random walk
// (F = I); here the slope reverts to 0 over slope_reversion_m (F = diag(exp(-d / L), 1)), because a vehicle
// keeping its lane drives parallel to the road's edges: a slope is a local event (a widening, a lane
// change), and a random-walk slope fitted to sparse evidence swings the far ends of the line. Observation: points
// (s_k, d_k) on the boundary, z = H x + v with H rows (s_k, 1) (eq. 21), v ~ N(0, R).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fleetslam {

struct LineKalmanOptions {
  double initial_sigma_a = 0.05, initial_sigma_b = 0.5;
  // Random-walk noise per metre driven.
  double walk_sigma_a_per_sqrt_m = 0.002, walk_sigma_b_per_sqrt_m = 0.015;
  double slope_reversion_m = 50.0;  // 0: random walk (seed 002)

  bool IsValid(std::string* error) const;
};

class LineKalman {
 public:
  LineKalman(const LineKalmanOptions& options, double a, double b);

  void Predict(double distance_m);
  // Points on the boundary, each with its standard deviation in d.
  void Update(const std::vector<Eigen::Vector2d>& points_sd, double sigma_d_m);

  double a() const { return x_(0); }
  double b() const { return x_(1); }
  double At(double s_m) const { return x_(0) * s_m + x_(1); }
  // Standard deviation of the predicted lateral distance at s.
  double SigmaAt(double s_m) const;
  const Eigen::Matrix2d& covariance() const { return P_; }

 private:
  LineKalmanOptions options_;
  Eigen::Vector2d x_;
  Eigen::Matrix2d P_;
};

}  // namespace fleetslam
