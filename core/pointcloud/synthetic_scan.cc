#include "core/pointcloud/synthetic_scan.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/common/math.h"

namespace fleetslam {

StatusOr<SyntheticScanner> SyntheticScanner::Create(const SyntheticScanOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("synthetic_scan." + error);
  return SyntheticScanner(options);
}

bool SyntheticScanner::AddCloud(int64_t /*stamp_ns*/, const Eigen::Isometry3d& T_odom_vehicle,
                                const std::vector<Eigen::Vector3f>& points_vehicle_m) {
  ++counts_.clouds_in;
  // Eq. 2: a new scan only after beta metres.
  const Eigen::Vector3d position = T_odom_vehicle.translation();
  if (has_last_ && (position - last_inserted_odom_m_).norm() < options_.insert_distance_m) return false;
  has_last_ = true;
  last_inserted_odom_m_ = position;
  ++counts_.clouds_inserted;

  WindowScan scan;
  scan.points_odom_m.reserve(points_vehicle_m.size());
  const Eigen::Isometry3f T = T_odom_vehicle.cast<float>();
  for (const Eigen::Vector3f& p : points_vehicle_m) {
    if (!p.allFinite() || p.z() < options_.min_height_m || p.z() > options_.max_height_m) continue;
    scan.points_odom_m.push_back(T * p);
  }
  window_.push_back(std::move(scan));
  while (static_cast<int>(window_.size()) > options_.window_scans) window_.pop_front();
  Classify(&window_.back());  // eq. 5: only P_{n+1} \ P_n
  return true;
}

void SyntheticScanner::Classify(WindowScan* scan) {
  if (scan->points_odom_m.empty()) return;
  // The search surface: every point of the window (eq. 2), the new scan's included.
  pcl::PointCloud<pcl::PointXYZ>::Ptr surface(new pcl::PointCloud<pcl::PointXYZ>);
  for (const WindowScan& w : window_) {
    for (const Eigen::Vector3f& p : w.points_odom_m) surface->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr input(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Eigen::Vector3f& p : scan->points_odom_m) input->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  // Eq. 3-4: least-squares plane of the neighbours within the radius (the eigenvector of the covariance's
  // smallest eigenvalue); found with a k-d tree over the window.
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(input);
  estimation.setSearchSurface(surface);
  estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  estimation.setRadiusSearch(options_.normal_radius_m);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  counts_.points_classified += scan->points_odom_m.size();
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const float n_z = normals[i].normal_z;
    // Fewer than three neighbours give no plane (PCL answers NaN): not a vertical point.
    if (!std::isfinite(n_z) || std::abs(n_z) >= options_.max_abs_normal_z) continue;
    scan->vertical_odom_m.push_back(scan->points_odom_m[i]);
  }
  counts_.points_vertical += scan->vertical_odom_m.size();
}

std::vector<Eigen::Vector2d> SyntheticScanner::Scan(const Eigen::Isometry3d& T_odom_vehicle) const {
  const Eigen::Isometry3d T_vehicle_odom = T_odom_vehicle.inverse();
  const double max_range2 = options_.max_range_m * options_.max_range_m;
  std::vector<Eigen::Vector2d> points;
  for (const WindowScan& w : window_) {
    for (const Eigen::Vector3f& p : w.vertical_odom_m) {
      const Eigen::Vector2d q = (T_vehicle_odom * p.cast<double>()).head<2>();  // projected onto z = 0
      if (q.squaredNorm() <= max_range2) points.push_back(q);
    }
  }
  if (options_.angle_bins == 0) return points;
  // Section 3.2.3: equal azimuth increments, each the minimum range among the end points in it.
  const int bins = options_.angle_bins;
  std::vector<double> best_range2(static_cast<std::size_t>(bins), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector2d> best(static_cast<std::size_t>(bins));
  for (const Eigen::Vector2d& q : points) {
    const double azimuth = std::atan2(q.y(), q.x());  // [-pi, pi]
    int bin = static_cast<int>(std::floor((azimuth + kPi) / (2.0 * kPi) * bins));
    bin = std::min(std::max(bin, 0), bins - 1);
    const auto b = static_cast<std::size_t>(bin);
    if (q.squaredNorm() < best_range2[b]) {
      best_range2[b] = q.squaredNorm();
      best[b] = q;
    }
  }
  std::vector<Eigen::Vector2d> binned;
  for (std::size_t b = 0; b < best.size(); ++b) {
    if (std::isfinite(best_range2[b])) binned.push_back(best[b]);
  }
  return binned;
}

}  // namespace fleetslam
