// Inserting range detections into a ProbabilityGrid by ray tracing (seed 003 section 4.2), with the sensor
// model of section 4.2.1 that keeps only the range uncertainty: cells the ray crossed well before the
// detection get the "free" probability, cells within two standard deviations of the detected range get
// 0.5 + (p_hit - 0.5) * exp(-(r - r_det)^2 / (2 sigma_r^2)).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mapping/probability_grid.h"

namespace fleetslam {

struct RayInsertionOptions {
  double p_hit = 0.70;            // peak occupancy probability at the detected range
  double p_free = 0.45;           // probability for cells the ray passed through
  double min_range_sigma_m = 0.2; // floor on sigma_r (sensor rms below the cell size is not resolvable)
  double max_free_ray_m = 80.0;   // free space is traced at most this far back from the detection
};

// One detection to insert: where the ray starts and where it ended, in the world frame.
struct Ray {
  Eigen::Vector2d origin_world_m;
  Eigen::Vector2d hit_world_m;
  double range_sigma_m = 0.0;  // 1-sigma range uncertainty
};

// Applies every ray; returns the bounding box of the touched cells (nullopt when nothing was touched).
std::optional<CellBounds> InsertRays(const std::vector<Ray>& rays, const RayInsertionOptions& options,
                                     ProbabilityGrid* grid);

}  // namespace fleetslam
