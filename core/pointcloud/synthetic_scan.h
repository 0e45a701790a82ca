// The synthetic 2D scan of seed 001 section 3.2: a tilted-down sensor's clouds accumulated in a rolling window
// in the odometry frame (eq. 2), the normal of each newly added point estimated from its neighbours in the
// window (eq. 3-4, PCL's NormalEstimation with a k-d tree radius search), only the new points classified each
// time (eq. 5), the vertical ones (|n_z| < max_abs_normal_z) kept, and the kept points of the whole window
// projected onto z = 0 of the current vehicle frame: a 2D scan from a virtual sensor at the vehicle's base
// (section 3.2.3), optionally re-sampled into equal azimuth bins at the nearest point of each.
//
// The window assumes the odometry is good over its length (w clouds, at least w x beta metres): the seed's
// assumption, and the reason the window lives in the odometry frame rather than in a corrected one.
// PCL stays in synthetic_scan.cc.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "core/common/status.h"
#include "core/sensor/synthetic_scan_options.h"

namespace fleetslam {

struct SyntheticScanCounts {
  uint64_t clouds_in = 0;
  uint64_t clouds_inserted = 0;     // entered the window (beta travelled since the previous one)
  uint64_t points_classified = 0;   // new points within the height band, classified once each (eq. 5)
  uint64_t points_vertical = 0;     // of those, kept as vertical
};

class SyntheticScanner {
 public:
  // INVALID_ARGUMENT naming the option when `options` are invalid.
  static StatusOr<SyntheticScanner> Create(const SyntheticScanOptions& options);

  // One cloud, its points in the vehicle frame (x forward, z up), taken at T_odom_vehicle (odometry frame).
  // Returns true when it entered the window: the first cloud, or one at least insert_distance_m from the
  // previous inserted one; the others are dropped (eq. 2's beta).
  bool AddCloud(int64_t stamp_ns, const Eigen::Isometry3d& T_odom_vehicle,
                const std::vector<Eigen::Vector3f>& points_vehicle_m);

  // The window's vertical points projected onto z = 0 of the vehicle frame at T_odom_vehicle, within
  // max_range_m; with angle_bins > 0 the nearest point of each non-empty azimuth bin, in bin order.
  std::vector<Eigen::Vector2d> Scan(const Eigen::Isometry3d& T_odom_vehicle) const;

  std::size_t window_size() const { return window_.size(); }
  const SyntheticScanCounts& counts() const { return counts_; }
  const SyntheticScanOptions& options() const { return options_; }

 private:
  explicit SyntheticScanner(const SyntheticScanOptions& options) : options_(options) {}

  struct WindowScan {
    std::vector<Eigen::Vector3f> points_odom_m;    // P_k: the cloud's points within the height band
    std::vector<Eigen::Vector3f> vertical_odom_m;  // Phi(P_k): those classified vertical when they were new
  };
  // Eq. 3-5: the normals of `scan`'s points from the window (which includes it); keeps the vertical ones.
  void Classify(WindowScan* scan);

  SyntheticScanOptions options_;
  std::deque<WindowScan> window_;
  bool has_last_ = false;
  Eigen::Vector3d last_inserted_odom_m_ = Eigen::Vector3d::Zero();
  SyntheticScanCounts counts_;
};

}  // namespace fleetslam
