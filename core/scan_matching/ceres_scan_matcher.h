// Scan-to-grid refinement by non-linear least squares: the continuous form of seed 003 section 4.5 (Gaussian
// blur, then gradient ascent on the blurred map), as in Hess et al. 2016 section IV-B. Minimises
//   sum_j r_j^2 (scan_match_costs_2d.h: r_j = s_j (1 - P_smooth(T p_j)))
//   + w_t^2 |t - t_guess|^2 + w_r^2 Wrap(yaw - yaw_guess)^2
// over T = T_grid_scan with Ceres (Levenberg-Marquardt, dense QR). Use it on a grid built with
// ScanMatchGridOptions::smoothing_sigma_m > 0 (about the radar's position noise): the basin of convergence
// is then a few sigma wide, so the guess should come from the correlative matcher or good odometry.
//
// Covariance of the result, for the scan-match factor, from the occupied-space residuals only (the
// regularisers encode the guess, i.e. odometry, which the pose graph holds as its own factor; counting it
// here too would count it twice). J is their m x 3 Jacobian at the optimum, r the residuals:
//   Sigma = (Omega_scan + Omega_floor)^-1 + Sigma_map
// - kSandwich (default): Omega_scan = H B^-1 H, the inverse of the M-estimator ("sandwich") covariance
//   H^-1 B H^-1 (Huber 1967; White 1982), with H the full Hessian of 1/2 |r|^2 (central differences of
//   J^T r) and B = sum_j r_j^2 J_j^T J_j. The minimiser of sum (1 - P)^2 is an M-estimator whose residuals do
//   not vanish at the true pose (blurred peaks are well below 1), so the Gauss-Newton H ~ J^T J misses most of
//   the curvature; the sandwich does not. Measured calibrated on synthetic scans (docs/scan-matching.md).
// - kGaussNewton: Omega_scan = J^T J / sigma2, sigma2 = |r|^2 / (m - 3), the textbook least-squares covariance
//   with an unknown residual variance (Seber & Wild 1989, section 2.1). The non-vanishing residuals enter
//   sigma2, so it is conservative, by a factor that grows with the blur (about 10 in sigma at 0.3 m).
// - Omega_floor = diag(1 / max_stddev_m^2, 1 / max_stddev_m^2, 1 / max_stddev_rad^2) bounds the variance of a
//   direction the scan does not constrain (a corridor's axis): Sigma stays finite and positive definite.
// - Sigma_map = diag(map_stddev_m^2, map_stddev_m^2, map_stddev_rad^2): the grid's own error, which more
//   points do not average away (points are otherwise taken as independent).
// Not ceres::Covariance: it uses every residual block (the regularisers too), assumes whitened residuals,
// and for a rank-deficient J fails or returns a pseudo-inverse with zero variance along the unconstrained
// direction - the opposite of what a factor needs.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/common/status.h"
#include "core/scan_matching/scan_match_grid.h"
#include "core/scan_matching/scan_point_cloud.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct CeresScanMatcherOptions {
  // Weights of the three terms (Cartographer's names). The occupied-space sum is a weighted mean, so its
  // weight does not grow with the number of points; the regularisers pull towards the guess, with w_t per m
  // and w_r per rad: a 0.1 m offset costs (0.1 w_t)^2 against at most occupied_space_weight^2.
  double occupied_space_weight = 1.0;
  double translation_weight = 0.1;
  double rotation_weight = 0.1;
  int max_num_iterations = 30;  // about 10 are needed from 0.3 m / 2 degrees away
  enum class Covariance { kSandwich, kGaussNewton };
  Covariance covariance = Covariance::kSandwich;
  // Bounds of the reported standard deviations along directions the scan does not constrain.
  double max_stddev_m = 10.0;
  double max_stddev_rad = 1.0;
  // The grid's own error, added to every covariance (about a tenth of a 0.1 m cell, what a grid built from
  // exact poses shows; raise it for submaps built from uncertain poses). 0: none.
  double map_stddev_m = 0.01;
  double map_stddev_rad = 0.0005;

  bool IsValid(std::string* error) const;
};

struct CeresMatch {
  Rigid2d T_grid_scan;
  double initial_cost = 0.0;  // Ceres' 1/2 sum of squared residuals, all terms
  double final_cost = 0.0;
  int iterations = 0;
  bool converged = false;     // Ceres reported convergence (not the iteration limit)
  double mean_probability = 0.0;  // weighted mean of P_smooth over the points at the result
  double residual_variance = 0.0;  // sigma2 above (|r|^2 / (m - 3))
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // of [x_m, y_m, yaw_rad], grid frame
};

class CeresScanMatcher {
 public:
  // INVALID_ARGUMENT naming the field for bad options.
  static StatusOr<std::unique_ptr<CeresScanMatcher>> Create(const CeresScanMatcherOptions& options);

  // Refines `initial_T_grid_scan`. INVALID_ARGUMENT for an invalid scan or guess.
  StatusOr<CeresMatch> Match(const ScanMatchGrid& grid, const ScanPointCloud& scan,
                             const Rigid2d& initial_T_grid_scan) const;

  const CeresScanMatcherOptions& options() const { return options_; }

 private:
  explicit CeresScanMatcher(const CeresScanMatcherOptions& options) : options_(options) {}
  CeresScanMatcherOptions options_;
};

}  // namespace fleetslam
