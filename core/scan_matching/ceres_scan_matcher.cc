#include "core/scan_matching/ceres_scan_matcher.h"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/optimization/pose2_manifold.h"
#include "core/scan_matching/scan_match_costs_2d.h"

namespace fleetslam {
namespace {

using RowMajorJacobian = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

bool EvaluateWithJacobian(const ceres::CostFunction& cost, const double* pose, int m, Eigen::VectorXd* r,
                          RowMajorJacobian* J) {
  r->resize(m);
  J->resize(m, 3);
  const double* parameters[1] = {pose};
  double* jacobians[1] = {J->data()};
  return cost.Evaluate(parameters, r->data(), jacobians);
}

// The Hessian of 1/2 |r|^2 by central differences of its gradient J^T r (bicubic interpolation is C1, so the
// gradient is continuous): 1e-4 m is a thousandth of a typical cell, 1e-5 rad moves a point at 50 m by 0.5 mm.
std::optional<Eigen::Matrix3d> GradientHessian(const ceres::CostFunction& cost, const double* pose, int m) {
  Eigen::Matrix3d H;
  Eigen::VectorXd r_plus, r_minus;
  RowMajorJacobian J_plus, J_minus;
  for (int k = 0; k < 3; ++k) {
    const double h = k < 2 ? 1e-4 : 1e-5;
    double plus[3] = {pose[0], pose[1], pose[2]};
    double minus[3] = {pose[0], pose[1], pose[2]};
    plus[k] += h;
    minus[k] -= h;
    if (!EvaluateWithJacobian(cost, plus, m, &r_plus, &J_plus) ||
        !EvaluateWithJacobian(cost, minus, m, &r_minus, &J_minus)) {
      return std::nullopt;
    }
    H.col(k) = (J_plus.transpose() * r_plus - J_minus.transpose() * r_minus) / (2.0 * h);
  }
  return Eigen::Matrix3d(0.5 * (H + H.transpose()));
}

}  // namespace

bool CeresScanMatcherOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(occupied_space_weight)) return fail("occupied_space_weight: must be finite and > 0");
  if (!non_negative(translation_weight)) return fail("translation_weight: must be finite and >= 0");
  if (!non_negative(rotation_weight)) return fail("rotation_weight: must be finite and >= 0");
  if (max_num_iterations < 1) return fail("max_num_iterations: must be >= 1");
  if (covariance != Covariance::kSandwich && covariance != Covariance::kGaussNewton) {
    return fail("covariance: must be kSandwich or kGaussNewton");
  }
  if (!positive(max_stddev_m)) return fail("max_stddev_m: must be finite and > 0");
  if (!positive(max_stddev_rad)) return fail("max_stddev_rad: must be finite and > 0");
  if (!non_negative(map_stddev_m)) return fail("map_stddev_m: must be finite and >= 0");
  if (!non_negative(map_stddev_rad)) return fail("map_stddev_rad: must be finite and >= 0");
  return true;
}

StatusOr<std::unique_ptr<CeresScanMatcher>> CeresScanMatcher::Create(const CeresScanMatcherOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("ceres scan matcher options: " + error);
  return std::unique_ptr<CeresScanMatcher>(new CeresScanMatcher(options));
}

StatusOr<CeresMatch> CeresScanMatcher::Match(const ScanMatchGrid& grid, const ScanPointCloud& scan,
                                             const Rigid2d& initial_T_grid_scan) const {
  FLEETSLAM_RETURN_IF_ERROR(ValidateScan(scan));
  FLEETSLAM_RETURN_IF_ERROR(ValidatePose(initial_T_grid_scan, "initial_T_grid_scan"));

  double pose[3] = {initial_T_grid_scan.x_m(), initial_T_grid_scan.y_m(), initial_T_grid_scan.yaw_rad()};
  Pose2Manifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::CostFunction* occupied = OccupiedSpaceCost2d::Create(grid, scan, options_.occupied_space_weight);
  problem.AddResidualBlock(occupied, nullptr, pose);
  if (options_.translation_weight > 0.0) {
    problem.AddResidualBlock(
        TranslationDeltaCost2d::Create(initial_T_grid_scan.translation(), options_.translation_weight), nullptr, pose);
  }
  if (options_.rotation_weight > 0.0) {
    problem.AddResidualBlock(RotationDeltaCost2d::Create(initial_T_grid_scan.yaw_rad(), options_.rotation_weight),
                             nullptr, pose);
  }
  problem.SetManifold(pose, &manifold);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options_.max_num_iterations;
  // The Gauss-Newton model of sum (1 - P)^2 is poor far from the optimum (large residuals, curved P); Ceres'
  // default initial trust region (1e4) wastes the first iterations on rejected steps. 1 halves the iterations
  // (measured: 18 -> 10 on average on the tests' room).
  solver_options.initial_trust_region_radius = 1.0;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  CeresMatch match;
  match.T_grid_scan = Rigid2d(Eigen::Vector2d(pose[0], pose[1]), pose[2]);
  match.initial_cost = summary.initial_cost;
  match.final_cost = summary.final_cost;
  match.iterations = static_cast<int>(summary.iterations.size()) - 1;  // the first entry is the initial point
  match.converged = summary.termination_type == ceres::CONVERGENCE;

  // The occupied-space residuals and their Jacobian at the optimum.
  const int m = static_cast<int>(scan.points_scan_m.size());
  Eigen::VectorXd r;
  RowMajorJacobian J;
  if (!EvaluateWithJacobian(*occupied, pose, m, &r, &J)) {
    return Internal("ceres scan matcher: evaluating the occupied-space residuals failed");
  }

  // Mean probability: P_j = 1 - r_j / s_j, with s_j^2 = weight^2 w_j / sum w, so sum_j w_j P_j / sum w
  // = 1 - sum_j s_j r_j / weight^2.
  double sum_w = 0.0;
  for (int j = 0; j < m; ++j) sum_w += scan.weight(static_cast<std::size_t>(j));
  double weighted_miss = 0.0;
  for (int j = 0; j < m; ++j) {
    const double s_j = options_.occupied_space_weight * std::sqrt(scan.weight(static_cast<std::size_t>(j)) / sum_w);
    weighted_miss += s_j * r[j];
  }
  match.mean_probability = 1.0 - weighted_miss / (options_.occupied_space_weight * options_.occupied_space_weight);
  match.residual_variance = r.squaredNorm() / std::max(1, m - 3);

  Eigen::Matrix3d information;
  if (options_.covariance == CeresScanMatcherOptions::Covariance::kGaussNewton) {
    information = J.transpose() * J / std::max(match.residual_variance, 1e-12);
  } else {
    const auto H = GradientHessian(*occupied, pose, m);
    if (!H) return Internal("ceres scan matcher: evaluating the occupied-space Hessian failed");
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d g = r[j] * J.row(j).transpose();
      B += g * g.transpose();
    }
    // B is singular only along a direction no residual depends on, where H vanishes too: a tiny ridge keeps
    // H B^-1 H (positive semidefinite for any symmetric H) near zero there.
    B.diagonal().array() += 1e-12 * std::max(B.trace(), 1e-300);
    information = *H * B.ldlt().solve(*H);
  }
  information = 0.5 * (information + information.transpose());
  information.diagonal() += Eigen::Vector3d(1.0 / (options_.max_stddev_m * options_.max_stddev_m),
                                            1.0 / (options_.max_stddev_m * options_.max_stddev_m),
                                            1.0 / (options_.max_stddev_rad * options_.max_stddev_rad));
  Eigen::Matrix3d covariance = information.ldlt().solve(Eigen::Matrix3d::Identity());
  covariance.diagonal() += Eigen::Vector3d(options_.map_stddev_m * options_.map_stddev_m,
                                           options_.map_stddev_m * options_.map_stddev_m,
                                           options_.map_stddev_rad * options_.map_stddev_rad);
  match.covariance = 0.5 * (covariance + covariance.transpose());
  return match;
}

}  // namespace fleetslam
