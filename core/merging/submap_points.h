// A finished submap's occupied cells as a point set, the input of scan-to-map matching between vehicles (the
// query side of a merge: its points are matched against another vehicle's submap grid) and of ICP (both sides).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/mapping/probability_grid.h"

namespace fleetslam {

// The centres of the cells whose probability is at least `min_probability`, in the grid's frame.
std::vector<Eigen::Vector2d> OccupiedCellCenters(const ProbabilityGrid& grid, double min_probability);

// One point per square voxel of `voxel_m` (the mean of its points), then at most `max_points` of them taken at a
// uniform stride (0: no limit). Deterministic: voxels are visited in index order.
std::vector<Eigen::Vector2d> DecimatePoints(const std::vector<Eigen::Vector2d>& points_m, double voxel_m,
                                            std::size_t max_points);

}  // namespace fleetslam
