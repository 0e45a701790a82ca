// Road-boundary accuracy, scored the way the seeds score themselves:
//  - seed 000 section 4: precision, recall and F over boundary cells within `radius_m` (30 m) of the vehicle,
//    pooled over all evaluated frames;
//  - seed 002 eq. 32-34: detection rate R_D = N_correct / (N_road + N_pseudo), and the true / false positive
//    rates R_TP = T_P / (T_P + F_P) and R_FP = F_N / (T_P + F_P), where seed 002 names F_P the road (here:
//    boundary cells) not detected and F_N the non-road (non-boundary cells) detected as road. A frame is
//    "correct" when its own F reaches `frame_correct_f`; N_pseudo counts frames with detections but no true
//    boundary in range.
#pragma once

#include <vector>

#include "core/common/status.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

using Polyline = std::vector<Eigen::Vector2d>;  // world frame, metres

struct BoundaryFrame {
  Rigid2d T_world_vehicle;
  std::vector<Polyline> estimated;
  std::vector<Polyline> reference;
};

struct BoundaryMetricsOptions {
  double radius_m = 30.0;
  double cell_m = 0.2;
  double tolerance_m = 0.5;
  double frame_correct_f = 0.8;
};

struct BoundaryMetrics {
  double precision = 0.0, recall = 0.0, f_score = 0.0;
  double detection_rate = 0.0, tpr = 0.0, fpr = 0.0;
  std::size_t frames = 0, frames_with_road = 0, frames_correct = 0, frames_pseudo = 0;
};

StatusOr<BoundaryMetrics> EvaluateBoundaries(const std::vector<BoundaryFrame>& frames, const BoundaryMetricsOptions& options);

}  // namespace fleetslam
