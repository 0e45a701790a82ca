#include "core/dataset/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {

StatusOr<Rigid2d> InterpolatePose2d(const std::vector<NuScenesEgoPose>& poses, int64_t stamp_ns) {
  if (poses.empty() || stamp_ns < poses.front().stamp_ns || stamp_ns > poses.back().stamp_ns) {
    return OutOfRange("ground-truth pose at " + std::to_string(stamp_ns) + " ns: outside the ego poses' time span");
  }
  auto it = std::lower_bound(poses.begin(), poses.end(), stamp_ns,
                             [](const NuScenesEgoPose& p, int64_t t) { return p.stamp_ns < t; });
  if (it == poses.begin()) return ProjectToPlane(it->T_global_vehicle);
  const NuScenesEgoPose& b = *it;
  const NuScenesEgoPose& a = *(it - 1);
  const Rigid2d pa = ProjectToPlane(a.T_global_vehicle), pb = ProjectToPlane(b.T_global_vehicle);
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  const double s = span > 0.0 ? static_cast<double>(stamp_ns - a.stamp_ns) / span : 0.0;
  return Rigid2d(pa.translation() + s * (pb.translation() - pa.translation()),
                 pa.yaw_rad() + s * NormalizeAngle(pb.yaw_rad() - pa.yaw_rad()));
}

StatusOr<EgoVelocity> FiniteDifferenceEgoVelocity(const std::vector<NuScenesEgoPose>& poses, int64_t stamp_ns,
                                                  double half_window_s) {
  const int64_t h = SecondsToNanos(half_window_s);
  const StatusOr<Rigid2d> before = InterpolatePose2d(poses, stamp_ns - h);
  const StatusOr<Rigid2d> now = InterpolatePose2d(poses, stamp_ns);
  const StatusOr<Rigid2d> after = InterpolatePose2d(poses, stamp_ns + h);
  if (!before.ok() || !now.ok() || !after.ok()) {
    return OutOfRange("ground-truth velocity at " + std::to_string(stamp_ns) + " ns: window outside the ego poses");
  }
  const double dt_s = 2.0 * NanosToSeconds(h);
  EgoVelocity v;
  v.velocity_vehicle_mps = now->rotation().transpose() * (after->translation() - before->translation()) / dt_s;
  v.yaw_rate_radps = NormalizeAngle(after->yaw_rad() - before->yaw_rad()) / dt_s;
  return v;
}

bool BoxFootprintContains(const NuScenesBox& box, const Eigen::Vector2d& point_global_m, int64_t stamp_ns,
                          double margin_m) {
  Eigen::Vector2d center = box.center_global_m.head<2>();
  if (box.velocity_global_mps) center += *box.velocity_global_mps * NanosToSeconds(stamp_ns - box.stamp_ns);
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-box.yaw_global_rad) * (point_global_m - center);
  // nuScenes size is (width, length, height); length lies along the box's x axis.
  return std::abs(d.x()) <= 0.5 * box.size_m.y() + margin_m && std::abs(d.y()) <= 0.5 * box.size_m.x() + margin_m;
}

}  // namespace fleetslam
