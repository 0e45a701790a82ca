// Correlative scan matching (Olson, "Real-time correlative scan matching", ICRA 2009): the exhaustive search
// of a window around an initial guess for the pose whose points hit the most probable cells, robust to a poor
// guess because it never follows a gradient. Two levels as in seed 001 section 4.4 (0.5 m and 0.1 m search
// grids): every yaw of the window is scored at the coarse level on a max-pooled grid (each coarse cell holds
// the max of the fine cells it covers, so a coarse score bounds the fine scores below it), then coarse
// candidates are refined best first until the next coarse bound falls below the best fine score. The result
// is exactly the best candidate of the full fine-level search (Olson 2009, section IV).
//
// Covariance: Olson 2009's estimate from the correlation surface. With x_i the candidate poses of a
// neighbourhood of the optimum (+-covariance_half_width cells and angular steps) and
// p_i = exp(sum_j w_j log P(T_i p_j)) * prior_i their likelihoods (points independent),
//   s = sum p_i,  u = sum p_i x_i,  K = sum p_i x_i x_i^T,  Sigma = K / s - u u^T / s^2,
// plus the variance of the search's quantisation, diag(res^2, res^2, step^2) / 12. Independence makes it
// optimistic for dense, correlated points; a direction the scan does not constrain (a corridor's axis) gets
// at most the neighbourhood's spread, ((2k + 1)^2 - 1) / 12 steps^2.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "core/common/math.h"
#include "core/common/status.h"
#include "core/scan_matching/internal/correlative_search.h"
#include "core/scan_matching/scan_match_grid.h"
#include "core/scan_matching/scan_point_cloud.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct CorrelativeScanMatcherOptions {
  // The window: +-linear along x and y, +-angular in yaw, around the initial guess. The default suits
  // matching a scan to the map around the vehicle with an odometry guess.
  double linear_search_window_m = 1.0;
  double angular_search_window_rad = 5.0 * kPi / 180.0;
  // The coarse level (seed 001: 0.5 m); the fine level is the grid's resolution. Rounded to a whole number of
  // fine cells; at or below the fine resolution the search has one level.
  double coarse_resolution_m = 0.5;
  // Optional prior towards the guess: score *= exp(-(w_t |t - t_guess|^2 + w_r (yaw - yaw_guess)^2)), with w_t
  // per m^2 and w_r per rad^2 (Cartographer's real-time matcher). 0: off, the window alone is the prior.
  double translation_delta_cost_weight = 0.0;
  double rotation_delta_cost_weight = 0.0;
  // The covariance neighbourhood, in fine cells and angular steps either side of the optimum.
  int covariance_half_width_cells = 5;
  int covariance_half_width_angle_steps = 5;

  bool IsValid(std::string* error) const;
};

struct CorrelativeMatch {
  Rigid2d T_grid_scan;
  double score = 0.0;  // weighted mean grid value of the points' cells, times the prior factor when enabled
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of [x_m, y_m, yaw_rad], grid frame
  int64_t candidates_scored = 0;                         // coarse and fine
};

class CorrelativeScanMatcher {
 public:
  // Precomputes the coarse max-pooled grid and the log-likelihoods of `grid` (which need not outlive the
  // matcher). INVALID_ARGUMENT naming the field for bad options.
  static StatusOr<std::unique_ptr<CorrelativeScanMatcher>> Create(const ScanMatchGrid& grid,
                                                                  const CorrelativeScanMatcherOptions& options);

  // The best pose of `scan` in the window around `initial_T_grid_scan`. INVALID_ARGUMENT for an empty or
  // invalid scan or a non-finite guess.
  StatusOr<CorrelativeMatch> Match(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan) const;

  // The same candidate by scoring every fine candidate of the window (slow; for tests and benchmarks).
  StatusOr<CorrelativeMatch> MatchExhaustive(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan) const;

  const CorrelativeScanMatcherOptions& options() const { return options_; }
  std::size_t MemoryBytes() const;

 private:
  CorrelativeScanMatcher(const ScanMatchGrid& grid, const CorrelativeScanMatcherOptions& options);
  // The search space around the guess and the scan rotated to each of its angles (inputs validated).
  struct Search {
    scan_matching_internal::SearchSpace space;
    std::vector<scan_matching_internal::DiscreteScan> scans;
  };
  StatusOr<Search> PrepareSearch(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan) const;
  // The match of the best candidate (pose, score, covariance); candidates_scored left to the caller.
  CorrelativeMatch ToMatch(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan,
                           const scan_matching_internal::SearchSpace& space,
                           const scan_matching_internal::Candidate& best) const;
  Eigen::Matrix3d Covariance(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan,
                             const scan_matching_internal::SearchSpace& space,
                             const scan_matching_internal::Candidate& best) const;

  CorrelativeScanMatcherOptions options_;
  scan_matching_internal::CellGeometry geometry_;
  int coarse_cells_;
  scan_matching_internal::MaxPoolGrid fine_;
  std::unique_ptr<scan_matching_internal::MaxPoolGrid> coarse_;  // null with one level
  scan_matching_internal::MaxPoolGrid log_likelihood_;          // log(max(P, floor)) per cell
  scan_matching_internal::DeltaPrior prior_;
};

}  // namespace fleetslam
