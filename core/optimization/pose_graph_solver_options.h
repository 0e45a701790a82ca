// Solver settings and the report shared by PoseGraph2d and PoseGraph3d.
//
// Both solve with Levenberg-Marquardt, SPARSE_NORMAL_CHOLESKY on SuiteSparse (CHOLMOD, AMD ordering).
// "Incremental" means: the ceres::Problem persists, each Add* appends one residual block in O(1), and
// OptimizeIncremental warm-starts from the current estimate with at most `incremental_max_iterations`
// iterations. One iteration is one sparse Cholesky of the normal equations, about linear in the number of
// nodes and factors for pose graphs, so the cost of one optimisation grows like the graph and not faster.
// With `incremental_window_nodes` > 0 only the newest nodes move (older ones are held constant and Ceres
// drops their factors from the linear system), which bounds it. OptimizeFull runs to convergence.
#pragma once

#include <cstddef>
#include <string>

#include "core/common/status.h"

namespace ceres {
class Problem;  // <ceres/problem.h>: included by the solvers, not by every options header
}  // namespace ceres

namespace fleetslam {

struct PoseGraphSolverOptions {
  // The gauge freedom (relative measurements do not determine the world frame): kAuto holds the first added
  // node constant unless some node is already held constant or position priors anchor at least two nodes.
  enum class Gauge { kAuto, kFixFirstNode, kNone };
  Gauge gauge = Gauge::kAuto;
  int incremental_max_iterations = 5;
  int incremental_window_nodes = 0;  // 0: every node moves in incremental optimisations
  int full_max_iterations = 200;
  double function_tolerance = 1e-12;  // relative cost decrease at which LM stops
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  int num_threads = 1;

  // False with an explanation in *error for out-of-range values.
  bool IsValid(std::string* error) const;
};

struct PoseGraphSolveReport {
  int iterations = 0;         // LM iterations (successful and rejected steps)
  double initial_cost = 0.0;  // Ceres cost: 0.5 * sum of robustified squared residuals
  double final_cost = 0.0;
  double wall_s = 0.0;
  bool converged = false;  // a tolerance was met (not the iteration cap)
  std::string summary;     // ceres::Solver::Summary::BriefReport()
};

// Index (in insertion order) of the first node a solve over the newest `window_nodes` nodes varies; the
// nodes before it are held constant. window_nodes <= 0, or a graph within the window: 0 (all vary).
std::size_t WindowStart(std::size_t num_nodes, int window_nodes);

// One solve of `problem` with the given iteration cap. INTERNAL when Ceres' solution is unusable.
StatusOr<PoseGraphSolveReport> SolvePoseGraph(const PoseGraphSolverOptions& options, int max_iterations,
                                              ceres::Problem* problem);

}  // namespace fleetslam
