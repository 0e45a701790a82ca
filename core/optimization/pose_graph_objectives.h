// Objectives of a pose graph at given poses, to compare solutions with published results.
//
// Chi2: the g2o chi-squared sum_e e^T Omega e of the error of RelativePoseError2d / RelativePoseError3d
//   (twice the Ceres cost of a graph without robust losses).
// SeSyncObjective: the objective of Rosen et al., "SE-Sync", IJRR 2019, Problem 1 / eq. (10), whose
//   certified global minima f* are published for the standard benchmarks:
//     f = sum_e kappa_e ||R_j - R_i R_ij||_F^2 + tau_e ||t_j - t_i - R_i t_ij||_2^2
//   (no 0.5 factor) with the precisions of SE-Sync's g2o reader (SESync_utils.cpp, read_g2o_file):
//     2D: tau = 2 / tr(Omega_tt^-1), kappa = Omega_thth
//     3D: tau = 3 / tr(Omega_tt^-1), kappa = 3 / (2 tr(Omega_RR^-1))
//   where Omega_tt, Omega_RR are the translation and rotation diagonal blocks of the information.
//   When the information couples translation and rotation (intel.g2o) this differs from taking the blocks
//   of the covariance Omega^-1; SeSyncPrecisionConvention selects which. Only the information-block
//   convention reproduces the published intel f* = 52.35 (the covariance blocks give 48.48 there).
#pragma once

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

enum class SeSyncPrecisionConvention {
  kInformationBlocks,  // SE-Sync's reader (default; reproduces the published f*)
  kCovarianceBlocks,   // the blocks of the full covariance Omega^-1
};

struct EdgePrecisions {
  double tau = 0.0;    // translational precision
  double kappa = 0.0;  // rotational concentration
};

EdgePrecisions SeSyncPrecisions2d(const Eigen::Matrix3d& information,
                                  SeSyncPrecisionConvention convention = SeSyncPrecisionConvention::kInformationBlocks);
EdgePrecisions SeSyncPrecisions3d(const Eigen::Matrix<double, 6, 6>& information,
                                  SeSyncPrecisionConvention convention = SeSyncPrecisionConvention::kInformationBlocks);

// Both fail with FAILED_PRECONDITION if an edge names a node without a pose in `graph`.
StatusOr<double> Chi2(const PoseGraphData& graph);
StatusOr<double> SeSyncObjective(const PoseGraphData& graph,
                                 SeSyncPrecisionConvention convention = SeSyncPrecisionConvention::kInformationBlocks);

}  // namespace fleetslam
