// Absolute trajectory error (ATE) of an estimate against a reference trajectory: the RMSE of the position
// differences after the least-squares rigid alignment of the estimate onto the reference (Umeyama,
// PAMI 1991, eqs. 38-41 with scale c = 1; Sturm et al., IROS 2012, eq. 8). Poses are matched by node id.
#pragma once

#include <map>

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

struct AbsoluteTrajectoryError {
  std::size_t matched_poses = 0;
  double rmse_m = 0.0;
  double mean_m = 0.0;
  double max_m = 0.0;
  double rotation_rmse_rad = 0.0;  // of the rotation differences after the same alignment
};

// FAILED_PRECONDITION when fewer than 3 ids are common to both.
StatusOr<AbsoluteTrajectoryError> ComputeAte(const std::map<PoseGraphNodeId, Rigid2d>& estimate,
                                             const std::map<PoseGraphNodeId, Rigid2d>& reference);
StatusOr<AbsoluteTrajectoryError> ComputeAte(const std::map<PoseGraphNodeId, Pose3d>& estimate,
                                             const std::map<PoseGraphNodeId, Pose3d>& reference);

}  // namespace fleetslam
