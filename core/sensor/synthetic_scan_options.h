// How a point-cloud sensor's clouds become a synthetic 2D scan (seed 001 section 3.2): part of the sensor's
// mount in the vehicle description, so each vehicle says how its own sensor is to be read. The component
// that does it is core/pointcloud/synthetic_scan.h; the vehicle YAML keys are in docs/configuration.md.
#pragma once

#include <string>

namespace fleetslam {

struct SyntheticScanOptions {
  // Seed 001 eq. 2: the rolling window holds the last `window_scans` clouds (w), a cloud entering it only once
  // the vehicle has travelled `insert_distance_m` (beta) since the previous one. The seed used w = 100,
  // beta = 0.02 m on a golf cart.
  int window_scans = 100;
  double insert_distance_m = 0.02;
  // Seed 001 eq. 3-4: each new point's normal from the plane fitted to the window's points within this radius.
  double normal_radius_m = 0.3;
  // A point is vertical (kept) when |n_z| < this; the seed's example is 0.5.
  double max_abs_normal_z = 0.5;
  // Only points between these heights above the vehicle frame's origin (z up) are classified.
  double min_height_m = 0.2;
  double max_height_m = 4.0;
  // The synthetic scan's points farther than this from the vehicle frame's origin are dropped.
  double max_range_m = 50.0;
  // 0: every kept point; N > 0: the scan is re-sampled into N equal azimuth bins over 360 degrees, keeping
  // the nearest point in each (seed 001 section 3.2.3, ray tracing to the minimum range).
  int angle_bins = 0;
  // The range uncertainty (1-sigma) given to the synthetic scan's rays in the occupancy grid.
  double range_sigma_m = 0.1;

  // False with a message naming the option ("normal_radius_m: must be > 0, got 0").
  bool IsValid(std::string* error) const;
  bool operator==(const SyntheticScanOptions& other) const;
  bool operator!=(const SyntheticScanOptions& other) const { return !(*this == other); }
};

}  // namespace fleetslam
