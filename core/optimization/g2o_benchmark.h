// The pose-graph benchmark behind `fleetslam optimize-g2o FILE --json`: load a g2o / TORO / iSAM file,
// initialise, optimise with the service's own PoseGraph2d / PoseGraph3d, and score the result with the g2o
// chi-squared, the SE-Sync objective (pose_graph_objectives.h) and, given a reference, the ATE.
#pragma once

#include <optional>
#include <string>

#include "core/common/status.h"
#include "core/optimization/g2o_io.h"
#include "core/optimization/pose_graph_data.h"
#include "core/optimization/trajectory_error.h"

namespace fleetslam {

struct G2oBenchmarkOptions {
  enum class Initialization {
    kChordal,   // chordal relaxation (chordal_initialization.h); default: odometry-quality starts fall into
                // local minima on M3500b (f 17604 instead of 3676) and MIT (1300 instead of 61.15)
    kFile,      // the file's vertices; edges-only files: chained odometry
    kOdometry,  // chained odometry, ignoring the file's vertices
  };
  Initialization initialization = Initialization::kChordal;
  // What the factors minimise. kSeSync weights each edge with SE-Sync's isotropic precisions (tau, kappa) so
  // that the optimum is comparable with the published f*; kChi2 uses the file's information matrices (the
  // maximum-likelihood estimate under g2o's noise model, as the service does). Both report both objectives.
  enum class Objective { kSeSync, kChi2 };
  Objective objective = Objective::kSeSync;
  PoseGraphFormat format = PoseGraphFormat::kAuto;
  int max_iterations = 200;
  int num_threads = 1;
  // Optional reference trajectory for the ATE: a pose graph file with vertices, or an edges-only noise-free
  // graph such as the iSAM groundtruth/*.txt files (whose chained odometry is the trajectory).
  std::string ground_truth_path;

  // False with an explanation in *error for out-of-range values.
  bool IsValid(std::string* error) const;
};

struct G2oBenchmarkReport {
  std::string path;
  int dimension = 2;
  std::size_t poses = 0;
  std::size_t edges = 0;
  std::string initialization;  // "file", "odometry" or "chordal"
  double chi2_initial = 0.0;   // g2o chi-squared at the initial poses
  double chi2_final = 0.0;
  double sesync_objective_initial = 0.0;
  double sesync_objective = 0.0;  // at the optimised poses; compare with the published f*
  int iterations = 0;
  bool converged = false;
  double load_s = 0.0;  // reading and parsing the file
  double initialization_s = 0.0;
  double solve_s = 0.0;                        // building the Ceres problem and solving
  double wall_s = 0.0;                         // initialization_s + solve_s
  std::string solver_summary;                  // Ceres' one-line report
  std::optional<AbsoluteTrajectoryError> ate;  // when ground_truth_path is set
  PoseGraphData optimized;                     // the graph with optimised poses (FormatG2o writes it)
};

// INVALID_ARGUMENT / NOT_FOUND for bad options or files (parse errors carry the line number);
// UNIMPLEMENTED for files with landmarks; never crashes on bad input.
StatusOr<G2oBenchmarkReport> RunG2oBenchmark(const std::string& path, const G2oBenchmarkOptions& options);

// Reads a reference trajectory (see G2oBenchmarkOptions::ground_truth_path).
StatusOr<PoseGraphData> ReadReferenceTrajectory(const std::string& path,
                                                PoseGraphFormat format = PoseGraphFormat::kAuto);

}  // namespace fleetslam
