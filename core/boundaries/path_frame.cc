#include "core/boundaries/path_frame.h"

#include <algorithm>
#include <cmath>

namespace fleetslam {

PathFrame::PathFrame(std::vector<Eigen::Vector2d> points, std::size_t vehicle_index) : points_(std::move(points)) {
  s_.resize(points_.size(), 0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) s_[i] = s_[i - 1] + (points_[i] - points_[i - 1]).norm();
  const double s0 = s_[std::min(vehicle_index, s_.size() - 1)];
  for (double& s : s_) s -= s0;
}

std::optional<Eigen::Vector2d> PathFrame::ToPath(const Eigen::Vector2d& p) const {
  double best = INFINITY;
  bool beyond = false;
  std::optional<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const Eigen::Vector2d a = points_[i], ab = points_[i + 1] - a;
    const double len = s_[i + 1] - s_[i];
    const double t = ab.dot(p - a) / (len * len);
    const bool outside = (t < 0.0 && i == 0) || (t > 1.0 && i + 2 == points_.size());
    const double tc = std::clamp(t, 0.0, 1.0);
    const Eigen::Vector2d q = a + tc * ab;
    const double dist = (p - q).norm();
    if (dist < best) {
      best = dist;
      beyond = outside;
      const Eigen::Vector2d u = ab / len;
      const double cross = u.x() * (p - q).y() - u.y() * (p - q).x();
      out = Eigen::Vector2d(s_[i] + tc * len, cross >= 0.0 ? dist : -dist);
    }
  }
  if (beyond) return std::nullopt;
  return out;
}

Eigen::Vector2d PathFrame::ToWorld(double s, double d) const {
  std::size_t i = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  i = std::clamp<std::size_t>(i, 1, points_.size() - 1) - 1;
  const Eigen::Vector2d a = points_[i], ab = points_[i + 1] - a;
  const double len = s_[i + 1] - s_[i];
  const Eigen::Vector2d u = ab / len, n(-u.y(), u.x());
  return a + (s - s_[i]) * u + d * n;
}

std::optional<PathFrame> MakePathFrame(const std::vector<Eigen::Vector3d>& poses, double curvature, double behind_m,
                                       double ahead_m, double step_m, double curvature_rate, double max_curvature) {
  if (poses.empty()) return std::nullopt;
  // Behind: walk back along the poses, keeping a point every step_m of path length.
  std::vector<Eigen::Vector2d> back{poses.back().head<2>()};
  double travelled = 0.0, since = 0.0;
  for (std::size_t i = poses.size() - 1; i-- > 0 && travelled < behind_m;) {
    const double seg = (poses[i].head<2>() - poses[i + 1].head<2>()).norm();
    travelled += seg;
    since += seg;
    if (since >= step_m) {
      back.push_back(poses[i].head<2>());
      since = 0.0;
    }
  }
  // A path shorter than behind_m (the first seconds of a drive, or of detections held back) is extended
  // straight back along its oldest heading, so the window behind the vehicle is not blind meanwhile.
  if (travelled < behind_m) {
    const Eigen::Vector2d first = poses.front().head<2>();
    if ((back.back() - first).norm() > 1e-3) back.push_back(first);
    const Eigen::Vector2d backwards(-std::cos(poses.front().z()), -std::sin(poses.front().z()));
    for (double d = step_m; travelled + d <= behind_m + 1e-9; d += step_m) back.push_back(first + d * backwards);
  }
  std::vector<Eigen::Vector2d> points(back.rbegin(), back.rend());
  const std::size_t vehicle_index = points.size() - 1;
  // Ahead: the clothoid, integrated in sub-steps of at most 0.5 m (exact arcs within each).
  Eigen::Vector2d p = poses.back().head<2>();
  double yaw = poses.back().z(), s = 0.0;
  const int sub = std::max(1, static_cast<int>(std::ceil(step_m / 0.5)));
  const double h = step_m / sub;
  while (s + step_m <= ahead_m + 1e-9) {
    for (int i = 0; i < sub; ++i) {
      const double k = std::clamp(curvature + curvature_rate * (s + 0.5 * h), -max_curvature, max_curvature);
      const Eigen::Vector2d local = std::abs(k) < 1e-9 ? Eigen::Vector2d(h, 0.0)
                                                        : Eigen::Vector2d(std::sin(k * h) / k, (1.0 - std::cos(k * h)) / k);
      p += Eigen::Vector2d(std::cos(yaw) * local.x() - std::sin(yaw) * local.y(), std::sin(yaw) * local.x() + std::cos(yaw) * local.y());
      yaw += k * h;
      s += h;
    }
    points.push_back(p);
  }
  if (points.size() < 2) return std::nullopt;
  return PathFrame(std::move(points), vehicle_index);
}

}  // namespace fleetslam
