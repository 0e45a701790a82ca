// The error terms of the Ceres scan matcher (ceres_scan_matcher.h): the continuous form of seed 003 section
// 4.5, where a scan is moved by gradient ascent on the Gaussian-blurred occupancy grid. Here the grid is
// interpolated bicubically (ceres::BiCubicInterpolator, C1-continuous) and the fit is a least-squares problem.
// Parameter block of each: the pose T_grid_scan as [x_m, y_m, yaw_rad] on a Pose2Manifold.
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <ceres/cubic_interpolation.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/optimization/pose2_manifold.h"
#include "core/scan_matching/scan_match_grid.h"
#include "core/scan_matching/scan_point_cloud.h"

namespace fleetslam {

// One residual per point j:
//   r_j = s_j (1 - P(R(yaw) p_j + t)),   s_j = occupied_space_weight * sqrt(w_j / sum_k w_k)
// with P the bicubic interpolation of the grid's cell values at cell centres, so that sum r_j^2 is the weighted
// mean of (1 - P)^2 times occupied_space_weight^2, whatever the number of points. The grid must outlive the
// cost function.
class OccupiedSpaceCost2d {
 public:
  OccupiedSpaceCost2d(const ScanMatchGrid& grid, const ScanPointCloud& scan, double occupied_space_weight)
      : grid_(grid), points_scan_m_(scan.points_scan_m) {
    double sum_w = 0.0;
    for (std::size_t j = 0; j < scan.points_scan_m.size(); ++j) sum_w += scan.weight(j);
    scales_.reserve(scan.points_scan_m.size());
    for (std::size_t j = 0; j < scan.points_scan_m.size(); ++j) {
      scales_.push_back(occupied_space_weight * std::sqrt(scan.weight(j) / sum_w));
    }
  }

  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    using std::cos;
    using std::sin;
    const ceres::Grid2D<float, 1> grid(grid_.data(), 0, grid_.height(), 0, grid_.width());
    const ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>> interpolator(grid);
    const T c = cos(pose[2]);
    const T s = sin(pose[2]);
    const double inv_res = 1.0 / grid_.resolution_m();
    for (std::size_t j = 0; j < points_scan_m_.size(); ++j) {
      const Eigen::Vector2d& p = points_scan_m_[j];
      const T x = c * p.x() - s * p.y() + pose[0];
      const T y = s * p.x() + c * p.y() + pose[1];
      // Cell (ix, iy)'s centre is at interpolation coordinate (row iy, column ix).
      const T col = (x - grid_.origin_m().x()) * inv_res - 0.5;
      const T row = (y - grid_.origin_m().y()) * inv_res - 0.5;
      T probability;
      interpolator.Evaluate(row, col, &probability);
      residual[j] = scales_[j] * (1.0 - probability);
    }
    return true;
  }

  // Ownership passes to the caller (normally a ceres::Problem).
  static ceres::CostFunction* Create(const ScanMatchGrid& grid, const ScanPointCloud& scan,
                                     double occupied_space_weight) {
    return new ceres::AutoDiffCostFunction<OccupiedSpaceCost2d, ceres::DYNAMIC, 3>(
        new OccupiedSpaceCost2d(grid, scan, occupied_space_weight), static_cast<int>(scan.points_scan_m.size()));
  }

 private:
  const ScanMatchGrid& grid_;
  const std::vector<Eigen::Vector2d> points_scan_m_;
  std::vector<double> scales_;
};

// Pulls the translation towards a target (the initial guess): r = w_t (t - t_target), 2 residuals.
class TranslationDeltaCost2d {
 public:
  TranslationDeltaCost2d(const Eigen::Vector2d& target_m, double weight) : target_m_(target_m), weight_(weight) {}

  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    residual[0] = weight_ * (pose[0] - target_m_.x());
    residual[1] = weight_ * (pose[1] - target_m_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& target_m, double weight) {
    return new ceres::AutoDiffCostFunction<TranslationDeltaCost2d, 2, 3>(new TranslationDeltaCost2d(target_m, weight));
  }

 private:
  const Eigen::Vector2d target_m_;
  const double weight_;
};

// Pulls the yaw towards a target: r = w_r Wrap(yaw - yaw_target), 1 residual.
class RotationDeltaCost2d {
 public:
  RotationDeltaCost2d(double target_yaw_rad, double weight) : target_yaw_rad_(target_yaw_rad), weight_(weight) {}

  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    residual[0] = weight_ * WrapAngle(pose[2] - target_yaw_rad_);
    return true;
  }

  static ceres::CostFunction* Create(double target_yaw_rad, double weight) {
    return new ceres::AutoDiffCostFunction<RotationDeltaCost2d, 1, 3>(new RotationDeltaCost2d(target_yaw_rad, weight));
  }

 private:
  const double target_yaw_rad_;
  const double weight_;
};

}  // namespace fleetslam
