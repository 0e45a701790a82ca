// Test helper: compares a cost function's Jacobians (AutoDiff) with central differences,
// J_k ~ (r(x + h e_k) - r(x - h e_k)) / (2 h), in the ambient coordinates of each parameter block.
// Used by the *_error_*_test.cc files; not part of the library.
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace fleetslam {
namespace testing {

// Largest |J_autodiff - J_numeric| over all entries of all blocks, relative to max(1, |J|).
inline double MaxJacobianError(const ceres::CostFunction& cost, std::vector<std::vector<double>> parameters,
                               double step = 1e-6) {
  const int num_residuals = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<const double*> blocks;
  for (const auto& p : parameters) blocks.push_back(p.data());
  std::vector<std::vector<double>> jacobians(sizes.size());
  std::vector<double*> jacobian_ptrs;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    jacobians[b].resize(static_cast<std::size_t>(num_residuals * sizes[b]));
    jacobian_ptrs.push_back(jacobians[b].data());
  }
  Eigen::VectorXd residual(num_residuals);
  if (!cost.Evaluate(blocks.data(), residual.data(), jacobian_ptrs.data())) return INFINITY;
  double worst = 0.0;
  Eigen::VectorXd plus(num_residuals), minus(num_residuals);
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      double& x = parameters[b][static_cast<std::size_t>(k)];
      const double original = x;
      x = original + step;
      if (!cost.Evaluate(blocks.data(), plus.data(), nullptr)) return INFINITY;
      x = original - step;
      if (!cost.Evaluate(blocks.data(), minus.data(), nullptr)) return INFINITY;
      x = original;
      for (int r = 0; r < num_residuals; ++r) {
        const double numeric = (plus[r] - minus[r]) / (2.0 * step);
        const double analytic = jacobians[b][static_cast<std::size_t>(r * sizes[b] + k)];  // row-major
        worst = std::max(worst, std::abs(numeric - analytic) / std::max(1.0, std::abs(analytic)));
      }
    }
  }
  return worst;
}

}  // namespace testing
}  // namespace fleetslam
