// A curvilinear frame along the vehicle's path: s is the arc length along the path (0 at the vehicle,
// negative behind it), d the signed distance to the left of it. Lines d = a s + b in this frame follow the
// road through bends and roundabouts, which is how boundaries are estimated segment by segment along the
// trajectory instead of as one straight line in the vehicle frame (seed 000 Fig. 8b fails that way).
// For a straight path it is exactly the vehicle frame of seed 000 eq. (7).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace fleetslam {

class PathFrame {
 public:
  // `points_world`: the path in driving order, consecutive points at least 1e-3 m apart, >= 2 of them;
  // `vehicle_index`: the point where s = 0.
  PathFrame(std::vector<Eigen::Vector2d> points_world, std::size_t vehicle_index);

  // (s, d) of a world point: its projection on the nearest path segment; nullopt when that projection falls
  // before the first or after the last point.
  std::optional<Eigen::Vector2d> ToPath(const Eigen::Vector2d& p_world) const;
  Eigen::Vector2d ToWorld(double s_m, double d_m) const;
  double s_min() const { return s_.front(); }
  double s_max() const { return s_.back(); }
  const std::vector<Eigen::Vector2d>& points() const { return points_; }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> s_;
};

// The path around a vehicle: its own poses behind it (newest last, world frame), resampled every `step_m` up
// to `behind_m` back (a shorter path continued straight back along its oldest heading), and ahead of it the
// clothoid kappa(s) = curvature_per_m + curvature_rate_per_m2 s (roads are laid out in clothoid transitions)
// from its current pose up to `ahead_m`, |kappa| at most
// max_curvature_per_m. Returns nullopt when fewer than two distinct points result.
std::optional<PathFrame> MakePathFrame(const std::vector<Eigen::Vector3d>& poses_x_y_yaw, double curvature_per_m,
                                       double behind_m, double ahead_m, double step_m,
                                       double curvature_rate_per_m2 = 0.0, double max_curvature_per_m = 0.1);

}  // namespace fleetslam
