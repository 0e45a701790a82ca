#include "core/scan_matching/scan_point_cloud.h"

#include <algorithm>
#include <cmath>

namespace fleetslam {

Status ValidateScan(const ScanPointCloud& scan) {
  if (scan.points_scan_m.empty()) return InvalidArgument("scan.points_scan_m: no points to match");
  for (std::size_t i = 0; i < scan.points_scan_m.size(); ++i) {
    if (!scan.points_scan_m[i].allFinite()) {
      return InvalidArgument("scan.points_scan_m[" + std::to_string(i) + "]: not finite");
    }
    if (scan.points_scan_m[i].norm() > kMaxScanRangeM) {
      return InvalidArgument("scan.points_scan_m[" + std::to_string(i) + "]: farther than " +
                             std::to_string(kMaxScanRangeM) + " m from the scan origin");
    }
  }
  if (scan.weights.empty()) return Status::Ok();
  if (scan.weights.size() != scan.points_scan_m.size()) {
    return InvalidArgument("scan.weights: " + std::to_string(scan.weights.size()) + " weights for " +
                           std::to_string(scan.points_scan_m.size()) + " points (give one per point or none)");
  }
  for (std::size_t i = 0; i < scan.weights.size(); ++i) {
    if (!(std::isfinite(scan.weights[i]) && scan.weights[i] > 0.0)) {
      return InvalidArgument("scan.weights[" + std::to_string(i) + "]: must be finite and > 0, got " +
                             std::to_string(scan.weights[i]));
    }
  }
  return Status::Ok();
}

Status ValidatePose(const Rigid2d& pose, const std::string& what) {
  if (!pose.translation().allFinite() || !std::isfinite(pose.yaw_rad())) {
    return InvalidArgument(what + ": pose is not finite");
  }
  if (pose.translation().norm() > kMaxPoseDistanceM) {
    return InvalidArgument(what + ": farther than " + std::to_string(kMaxPoseDistanceM) + " m from the grid origin");
  }
  return Status::Ok();
}

double MaxRange(const ScanPointCloud& scan) {
  double max_range_m = 0.0;
  for (const Eigen::Vector2d& p : scan.points_scan_m) max_range_m = std::max(max_range_m, p.norm());
  return max_range_m;
}

}  // namespace fleetslam
