// Planar ICP between two point sets with PCL (pcl::IterativeClosestPoint with a 2D transformation estimate, so
// the result stays in SE(2)): the "ICP" refinement of seed 001 section 4.2 (Algorithm 1's ScanMatching, with
// the correspondence distance d_th of its Table 1 experiment). PCL's headers stay in the .cc: one translation
// unit pays their compile cost.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct Icp2dOptions {
  double max_correspondence_m = 1.0;  // d_th; seed 001's experiment used 2.5 m on lidar at road scale
  int max_iterations = 40;
  double transformation_epsilon = 1e-8;
  // The share of source points within inlier_distance_m of a target point after alignment (the overlap).
  double inlier_distance_m = 0.3;

  bool IsValid(std::string* error) const;
};

struct Icp2dResult {
  Rigid2d T_target_source;
  bool converged = false;
  double fitness_m2 = 0.0;     // PCL's mean squared distance of the correspondences within d_th
  double inlier_fraction = 0.0;
};

// Aligns `source_m` onto `target_m` starting from `initial_T_target_source`. INVALID_ARGUMENT for bad options
// or fewer than 3 points on a side.
StatusOr<Icp2dResult> AlignIcp2d(const std::vector<Eigen::Vector2d>& source_m,
                                 const std::vector<Eigen::Vector2d>& target_m,
                                 const Rigid2d& initial_T_target_source, const Icp2dOptions& options);

}  // namespace fleetslam
