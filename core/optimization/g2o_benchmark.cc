#include "core/optimization/g2o_benchmark.h"

#include <chrono>

#include "core/optimization/chordal_initialization.h"
#include "core/optimization/odometry_initialization.h"
#include "core/optimization/pose_graph_2d.h"
#include "core/optimization/pose_graph_3d.h"
#include "core/optimization/pose_graph_objectives.h"

namespace fleetslam {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

PoseGraphSolverOptions SolverOptions(const G2oBenchmarkOptions& options) {
  PoseGraphSolverOptions solver;
  solver.full_max_iterations = options.max_iterations;
  solver.num_threads = options.num_threads;
  return solver;
}

// Builds the service's pose graph from `graph`, solves it to convergence and writes the poses back.
template <typename Graph>
Status AddFixedAndSolve(Graph& pose_graph, const PoseGraphData& graph, PoseGraphSolveReport* report) {
  for (const PoseGraphNodeId id : graph.fixed_ids) FLEETSLAM_RETURN_IF_ERROR(pose_graph.SetNodeConstant(id, true));
  StatusOr<PoseGraphSolveReport> solved = pose_graph.OptimizeFull();
  if (!solved.ok()) return solved.status();
  *report = *solved;
  return Status::Ok();
}

// The information that makes the factor's ||r||^2 the SE-Sync objective of the edge (pose_graph_objectives.h):
// ||R_j - R_i R_ij||_F^2 = 8 sin^2(theta_e / 2) and |vec(q_e)| = sin(theta_e / 2), so in 3D
// kappa ||.||_F^2 = 8 kappa |vec(q_e)|^2 exactly; in 2D it is 2 kappa theta_e^2 up to O(theta_e^4).
// ||t_j - t_i - R_i t_ij|| = ||e_t|| as R_i R_ij is a rotation.
Eigen::Matrix3d SeSyncInformation(const Eigen::Matrix3d& information) {
  const EdgePrecisions p = SeSyncPrecisions2d(information);
  return Eigen::Vector3d(p.tau, p.tau, 2.0 * p.kappa).asDiagonal();
}
Eigen::Matrix<double, 6, 6> SeSyncInformation(const Eigen::Matrix<double, 6, 6>& information) {
  const EdgePrecisions p = SeSyncPrecisions3d(information);
  Eigen::Matrix<double, 6, 1> d;
  d << p.tau, p.tau, p.tau, 8.0 * p.kappa, 8.0 * p.kappa, 8.0 * p.kappa;
  return d.asDiagonal();
}

template <typename Matrix>
Matrix FactorInformation(const G2oBenchmarkOptions& options, const Matrix& information) {
  return options.objective == G2oBenchmarkOptions::Objective::kSeSync ? SeSyncInformation(information) : information;
}

Status Optimize2d(const G2oBenchmarkOptions& options, PoseGraphData* graph, PoseGraphSolveReport* report) {
  StatusOr<std::unique_ptr<PoseGraph2d>> created = PoseGraph2d::Create(SolverOptions(options));
  if (!created.ok()) return created.status();
  PoseGraph2d& pose_graph = **created;
  for (const auto& [id, T] : graph->poses_2d) FLEETSLAM_RETURN_IF_ERROR(pose_graph.AddNode(id, T));
  for (const PoseGraphEdge2d& e : graph->edges_2d) {
    const RelativePoseKind kind =
        IsOdometryEdge(e.from_id, e.to_id) ? RelativePoseKind::kOdometry : RelativePoseKind::kLoopClosure;
    FLEETSLAM_RETURN_IF_ERROR(
        pose_graph.AddRelativePose(kind, e.from_id, e.to_id, e.T_from_to, FactorInformation(options, e.information)));
  }
  FLEETSLAM_RETURN_IF_ERROR(AddFixedAndSolve(pose_graph, *graph, report));
  graph->poses_2d = pose_graph.Poses();
  return Status::Ok();
}

Status Optimize3d(const G2oBenchmarkOptions& options, PoseGraphData* graph, PoseGraphSolveReport* report) {
  StatusOr<std::unique_ptr<PoseGraph3d>> created = PoseGraph3d::Create(SolverOptions(options));
  if (!created.ok()) return created.status();
  PoseGraph3d& pose_graph = **created;
  for (const auto& [id, T] : graph->poses_3d) FLEETSLAM_RETURN_IF_ERROR(pose_graph.AddNode(id, T));
  for (const PoseGraphEdge3d& e : graph->edges_3d) {
    FLEETSLAM_RETURN_IF_ERROR(
        pose_graph.AddRelativePose(e.from_id, e.to_id, e.T_from_to, FactorInformation(options, e.information)));
  }
  FLEETSLAM_RETURN_IF_ERROR(AddFixedAndSolve(pose_graph, *graph, report));
  graph->poses_3d = pose_graph.Poses();
  return Status::Ok();
}

Status Initialize(G2oBenchmarkOptions::Initialization initialization, PoseGraphData* graph, std::string* name) {
  using Init = G2oBenchmarkOptions::Initialization;
  if (initialization == Init::kChordal) {
    *name = "chordal";
    return InitializeChordal(graph);
  }
  if (initialization == Init::kFile && graph->num_poses() > 0) {
    *name = "file";
    return Status::Ok();
  }
  *name = "odometry";
  graph->poses_2d.clear();
  graph->poses_3d.clear();
  return InitializeByChainingOdometry(graph);
}

}  // namespace

bool G2oBenchmarkOptions::IsValid(std::string* error) const {
  if (max_iterations < 1 || num_threads < 1) {
    if (error != nullptr) *error = "max_iterations and num_threads must be >= 1";
    return false;
  }
  return true;
}

StatusOr<PoseGraphData> ReadReferenceTrajectory(const std::string& path, PoseGraphFormat format) {
  StatusOr<PoseGraphData> reference = ReadPoseGraphFile(path, format);
  if (!reference.ok()) return reference.status();
  if (reference->num_poses() == 0) {
    const Status status = InitializeByChainingOdometry(&*reference);
    if (!status.ok()) return status.WithContext(path);
  }
  return reference;
}

StatusOr<G2oBenchmarkReport> RunG2oBenchmark(const std::string& path, const G2oBenchmarkOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("benchmark options: " + error);
  G2oBenchmarkReport report;
  report.path = path;
  Clock::time_point start = Clock::now();
  StatusOr<PoseGraphData> loaded = ReadPoseGraphFile(path, options.format);
  if (!loaded.ok()) return loaded.status();
  PoseGraphData& graph = *loaded;
  if (!graph.landmarks_2d.empty()) {
    return Unimplemented(path + ": landmark observations are read but not optimised yet");
  }
  if (graph.num_edges() == 0) return InvalidArgument(path + ": the graph has no edges");
  report.load_s = SecondsSince(start);

  start = Clock::now();
  const Status initialized = Initialize(options.initialization, &graph, &report.initialization);
  if (!initialized.ok()) return initialized.WithContext(path);
  report.initialization_s = SecondsSince(start);
  report.dimension = graph.dimension;
  report.poses = graph.num_poses();
  report.edges = graph.num_edges();
  StatusOr<double> chi2 = Chi2(graph);
  if (!chi2.ok()) return chi2.status().WithContext(path);
  report.chi2_initial = *chi2;
  report.sesync_objective_initial = SeSyncObjective(graph).value();

  start = Clock::now();
  PoseGraphSolveReport solve;
  const Status optimized =
      graph.dimension == 2 ? Optimize2d(options, &graph, &solve) : Optimize3d(options, &graph, &solve);
  if (!optimized.ok()) return optimized.WithContext(path);
  report.solve_s = SecondsSince(start);
  report.wall_s = report.initialization_s + report.solve_s;
  report.iterations = solve.iterations;
  report.converged = solve.converged;
  report.solver_summary = solve.summary;
  report.chi2_final = Chi2(graph).value();
  report.sesync_objective = SeSyncObjective(graph).value();

  if (!options.ground_truth_path.empty()) {
    StatusOr<PoseGraphData> reference = ReadReferenceTrajectory(options.ground_truth_path, PoseGraphFormat::kAuto);
    if (!reference.ok()) return reference.status();
    if (reference->dimension != graph.dimension) {
      return InvalidArgument(options.ground_truth_path + ": reference is " + std::to_string(reference->dimension) +
                             "D, the graph " + std::to_string(graph.dimension) + "D");
    }
    StatusOr<AbsoluteTrajectoryError> ate = graph.dimension == 2 ? ComputeAte(graph.poses_2d, reference->poses_2d)
                                                                 : ComputeAte(graph.poses_3d, reference->poses_3d);
    if (!ate.ok()) return ate.status().WithContext(options.ground_truth_path);
    report.ate = *ate;
  }
  report.optimized = std::move(graph);
  return report;
}

}  // namespace fleetslam
