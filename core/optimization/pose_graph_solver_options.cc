#include "core/optimization/pose_graph_solver_options.h"

#include <ceres/problem.h>
#include <ceres/solver.h>

namespace fleetslam {

bool PoseGraphSolverOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (incremental_max_iterations < 1) return fail("incremental_max_iterations: must be >= 1");
  if (full_max_iterations < 1) return fail("full_max_iterations: must be >= 1");
  if (incremental_window_nodes < 0) return fail("incremental_window_nodes: must be >= 0 (0: no window)");
  if (!(function_tolerance >= 0.0)) return fail("function_tolerance: must be >= 0");
  if (!(gradient_tolerance >= 0.0)) return fail("gradient_tolerance: must be >= 0");
  if (!(parameter_tolerance >= 0.0)) return fail("parameter_tolerance: must be >= 0");
  if (num_threads < 1) return fail("num_threads: must be >= 1");
  return true;
}

namespace {

ceres::Solver::Options MakeCeresOptions(const PoseGraphSolverOptions& options, int max_iterations) {
  ceres::Solver::Options ceres_options;
  ceres_options.minimizer_type = ceres::TRUST_REGION;
  ceres_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  ceres_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  ceres_options.max_num_iterations = max_iterations;
  ceres_options.function_tolerance = options.function_tolerance;
  ceres_options.gradient_tolerance = options.gradient_tolerance;
  ceres_options.parameter_tolerance = options.parameter_tolerance;
  ceres_options.num_threads = options.num_threads;
  ceres_options.logging_type = ceres::SILENT;
  ceres_options.minimizer_progress_to_stdout = false;
  return ceres_options;
}

PoseGraphSolveReport ToReport(const ceres::Solver::Summary& summary) {
  PoseGraphSolveReport report;
  report.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.wall_s = summary.total_time_in_seconds;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.summary = summary.BriefReport();
  return report;
}

}  // namespace

std::size_t WindowStart(std::size_t num_nodes, int window_nodes) {
  return window_nodes > 0 && num_nodes > static_cast<std::size_t>(window_nodes)
             ? num_nodes - static_cast<std::size_t>(window_nodes)
             : 0;
}

StatusOr<PoseGraphSolveReport> SolvePoseGraph(const PoseGraphSolverOptions& options, int max_iterations,
                                              ceres::Problem* problem) {
  ceres::Solver::Summary summary;
  ceres::Solve(MakeCeresOptions(options, max_iterations), problem, &summary);
  if (!summary.IsSolutionUsable()) return Internal("pose graph optimisation failed: " + summary.message);
  return ToReport(summary);
}

}  // namespace fleetslam
