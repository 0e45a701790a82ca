#include "core/merging/icp_2d.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include <cmath>
#include <memory>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr ToCloud(const std::vector<Eigen::Vector2d>& points_m) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points_m.size());
  for (const Eigen::Vector2d& p : points_m) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

Eigen::Matrix4f ToMatrix(const Rigid2d& T) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  const float c = static_cast<float>(std::cos(T.yaw_rad())), s = static_cast<float>(std::sin(T.yaw_rad()));
  m(0, 0) = c;
  m(0, 1) = -s;
  m(1, 0) = s;
  m(1, 1) = c;
  m(0, 3) = static_cast<float>(T.x_m());
  m(1, 3) = static_cast<float>(T.y_m());
  return m;
}

Rigid2d FromMatrix(const Eigen::Matrix4f& m) {
  return Rigid2d({static_cast<double>(m(0, 3)), static_cast<double>(m(1, 3))},
                 std::atan2(static_cast<double>(m(1, 0)), static_cast<double>(m(0, 0))));
}

}  // namespace

bool Icp2dOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("max_correspondence_m", max_correspondence_m)
      .AtLeast("max_iterations", max_iterations, 1)
      .NonNegative("transformation_epsilon", transformation_epsilon)
      .Positive("inlier_distance_m", inlier_distance_m)
      .ok();
}

StatusOr<Icp2dResult> AlignIcp2d(const std::vector<Eigen::Vector2d>& source_m,
                                 const std::vector<Eigen::Vector2d>& target_m,
                                 const Rigid2d& initial_T_target_source, const Icp2dOptions& options) {
  if (std::string e; !options.IsValid(&e)) return InvalidArgument("icp: " + e);
  if (source_m.size() < 3 || target_m.size() < 3) {
    return InvalidArgument("icp: needs at least 3 points on each side (source " + std::to_string(source_m.size()) +
                           ", target " + std::to_string(target_m.size()) + ")");
  }
  const Cloud::Ptr source = ToCloud(source_m);
  const Cloud::Ptr target = ToCloud(target_m);
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setTransformationEstimation(
      std::make_shared<pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>>());
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(options.max_correspondence_m);
  icp.setMaximumIterations(options.max_iterations);
  icp.setTransformationEpsilon(options.transformation_epsilon);
  Cloud aligned;
  icp.align(aligned, ToMatrix(initial_T_target_source));

  Icp2dResult result;
  result.converged = icp.hasConverged();
  result.T_target_source = FromMatrix(icp.getFinalTransformation());
  result.fitness_m2 = icp.getFitnessScore(options.max_correspondence_m);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  std::vector<int> index(1);
  std::vector<float> distance2(1);
  const double inlier2 = options.inlier_distance_m * options.inlier_distance_m;
  std::size_t inliers = 0;
  for (const Eigen::Vector2d& p : source_m) {
    const Eigen::Vector2d q = result.T_target_source * p;
    const pcl::PointXYZ query(static_cast<float>(q.x()), static_cast<float>(q.y()), 0.0f);
    if (tree.nearestKSearch(query, 1, index, distance2) == 1 && distance2[0] <= inlier2) ++inliers;
  }
  result.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(source_m.size());
  return result;
}

}  // namespace fleetslam
