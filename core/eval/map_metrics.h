// Occupancy-map accuracy against the true occupied space: precision, recall and F1 of occupied cells at a
// stated tolerance.
//
// Precision: the share of the estimate's occupied cells that have a true occupied cell within the tolerance.
// Recall: the share of true occupied cells that the estimate observed (known, not unknown) and that have an
// estimated occupied cell within the tolerance; true cells the vehicles never saw are left out, so recall
// measures what was mapped from what was seen, and `observed_fraction` reports how much was seen.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/common/status.h"
#include "core/mapping/grid_raster.h"

namespace fleetslam {

struct MapMetricsOptions {
  int occupied_percent = 65;  // a cell is occupied at or above this probability (map_server's occupied_thresh)
  double tolerance_m = 0.5;
};

struct MapMetrics {
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  std::size_t estimated_occupied = 0;
  std::size_t reference_cells = 0;       // true occupied cells inside the estimate's extent
  std::size_t reference_observed = 0;    // of those, cells the estimate knows
  double observed_fraction = 0.0;
};

// `reference_points_m`: points on true surfaces (world frame), dense enough to touch every occupied cell
// (e.g. sampled every half cell along walls).
StatusOr<MapMetrics> EvaluateMap(const GridRaster& estimate, const std::vector<Eigen::Vector2d>& reference_points_m,
                                 const MapMetricsOptions& options);

// Points every `step_m` along a segment / around a circle, for building reference_points_m.
void SampleSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step_m, std::vector<Eigen::Vector2d>* out);
void SampleCircle(const Eigen::Vector2d& center, double radius_m, double step_m, std::vector<Eigen::Vector2d>* out);

}  // namespace fleetslam
