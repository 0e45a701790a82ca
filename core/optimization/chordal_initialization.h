// Initial poses that do not depend on the odometry chain: chordal relaxation of the rotations followed by
// the linear least-squares translations (Carlone, Tron, Daniilidis, Dellaert, "Initialization techniques
// for 3D SLAM: a survey on rotation estimation and its use in pose graph optimization", ICRA 2015, sec. IV;
// Martinec & Pajdla, CVPR 2007).
//
// Step 1 (eq. 9 there): relax R_i in SO(d) to unconstrained d x d matrices and solve the linear least squares
//   min sum_e kappa_e ||R_j - R_i R_ij||_F^2,   R_root fixed,
//   in 2D over the first columns r_i = (cos th_i, sin th_i) only (r_j = R(th_ij) r_i; 2D rotations commute),
//   in 3D over vec(R_i) (vec(R_i R_ij) = (R_ij^T kron I_3) vec(R_i)); then project each onto SO(d)
//   (2D: th = atan2; 3D: nearest rotation by SVD, U diag(1, 1, det(U V^T)) V^T).
// Step 2: with rotations fixed, the translation error of RelativePoseError2d/3d is linear in t:
//   min sum_e || R_ij^T (R_i^T (t_j - t_i) - t_ij) ||^2_{Omega_tt},   t_root fixed.
// Both are sparse normal equations (graph Laplacians) solved by sparse LDL^T with AMD ordering.
// kappa_e is the SE-Sync rotational precision (pose_graph_objectives.h).
//
// Gauss-Newton from here avoids the local minima that a noisy odometry start leads into (M3500b).
#pragma once

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

// Replaces the poses of all nodes named by edges. The root (smallest id) keeps its pose if it had one.
// FAILED_PRECONDITION if the graph is not connected.
Status InitializeChordal(PoseGraphData* graph);

}  // namespace fleetslam
