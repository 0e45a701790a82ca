// Road-boundary accuracy, scored the way the seeds score themselves:
//  - seed 000 section 4: precision, recall and F over boundary cells within `radius_m` (30 m) of the vehicle,
//    pooled over all evaluated frames;
//  - seed 002 eq. 32-34: detection rate R_D = N_correct / (N_road + N_pseudo), and the true / false positive
//    rates R_TP = T_P / (T_P + F_P) and R_FP = F_N / (T_P + F_P), where seed 002 names F_P the road (here:
//    boundary cells) not detected and F_N the non-road (non-boundary cells) detected as road. A frame is
//    "correct" when its own F reaches `frame_correct_f`; N_pseudo counts frames with detections but no true
//    boundary in range.
#pragma once

#include <string>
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
  double region_length_m = 10.0;  // along the vehicle's x axis, for BoundaryMetrics::regions
};

// The score of the cells in one region around the vehicle: one side (left: y >= 0 in the vehicle frame) and
// one stretch [x_min_m, x_max_m) along its x axis. Where a method fails (far ahead, one side) shows here.
struct BoundaryRegionMetrics {
  bool left = true;
  double x_min_m = 0.0, x_max_m = 0.0;
  std::size_t estimated = 0, estimated_matched = 0, reference = 0, reference_matched = 0;
  double precision() const { return estimated ? static_cast<double>(estimated_matched) / static_cast<double>(estimated) : 0.0; }
  double recall() const { return reference ? static_cast<double>(reference_matched) / static_cast<double>(reference) : 0.0; }
};

struct BoundaryMetrics {
  double precision = 0.0, recall = 0.0, f_score = 0.0;
  double detection_rate = 0.0, tpr = 0.0, fpr = 0.0;
  std::size_t frames = 0, frames_with_road = 0, frames_correct = 0, frames_pseudo = 0;
  std::vector<BoundaryRegionMetrics> regions;  // left then right, each from -radius_m (behind) to +radius_m (ahead)
};

// A road as the evaluator sees it (the truth file's "roads"): its centreline sampled as a polyline, and its
// width edge to edge of the drivable surface.
struct RoadCentreline {
  std::string name;
  Polyline centreline;
  double width_m = 0.0;
  bool closed = false;
};

// The roads a vehicle at `position_m` is on: those whose centreline passes within width_m / 2 + `margin_m` of
// it (indices into `roads`, ascending). On a dual carriageway that is the carriageway driven, not the other.
std::vector<std::size_t> RoadsAt(const std::vector<RoadCentreline>& roads, const Eigen::Vector2d& position_m,
                                 double margin_m = 1.0);

// The lines that belong to one of `roads`, where `line_roads[k]` is the road of `lines[k]`. If `line_roads`
// is not parallel to `lines` (a truth file written before road_boundary_roads), every line.
std::vector<Polyline> LinesOfRoads(const std::vector<Polyline>& lines, const std::vector<std::size_t>& line_roads,
                                   const std::vector<std::size_t>& roads);

StatusOr<BoundaryMetrics> EvaluateBoundaries(const std::vector<BoundaryFrame>& frames, const BoundaryMetricsOptions& options);

}  // namespace fleetslam
