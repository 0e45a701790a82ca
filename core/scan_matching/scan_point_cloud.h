// The input every scan matcher takes: a set of points in the scan's own frame, typically the static
// detections of a few radar cycles accumulated into one frame (a single radar cycle is too sparse to match).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

struct ScanPointCloud {
  std::vector<Eigen::Vector2d> points_scan_m;  // in the scan frame; its origin is the pose being estimated
  // Empty: every point weighs 1. Otherwise one finite weight > 0 per point (e.g. detections merged into a
  // point, or a confidence); scores become weighted means.
  std::vector<double> weights;

  double weight(std::size_t i) const { return weights.empty() ? 1.0 : weights[i]; }
};

// Bounds that keep cell indices far from integer overflow at any sensible resolution.
inline constexpr double kMaxScanRangeM = 1e5;     // no sensor sees farther
inline constexpr double kMaxPoseDistanceM = 1e7;  // from the grid origin: planet scale

// OK, or INVALID_ARGUMENT naming the field: no points, a non-finite point or one beyond kMaxScanRangeM, a
// weight count that differs from the point count, or a weight that is not finite and > 0.
Status ValidateScan(const ScanPointCloud& scan);

// INVALID_ARGUMENT naming `what` when the pose is not finite or beyond kMaxPoseDistanceM.
Status ValidatePose(const Rigid2d& pose, const std::string& what);

// The largest distance of a point from the scan origin (0 for an empty scan).
double MaxRange(const ScanPointCloud& scan);

}  // namespace fleetslam
