// The world the simulator's radars see: static wall segments (buildings, guardrails, curbs, parked trucks),
// round objects (poles, trees, parked cars seen as strong point reflectors), and moving road users.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace fleetslam::sim {

struct Wall {
  Eigen::Vector2d a_m, b_m;
  double rcs_dbsm = 10.0;
};

struct Pole {
  Eigen::Vector2d center_m;
  double radius_m = 0.15;
  double rcs_dbsm = 5.0;
};

struct RayHit {
  double range_m = 0.0;
  double rcs_dbsm = 0.0;
  double incidence_cos = 1.0;  // |cos| of the angle between the ray and the surface normal
};

struct World {
  std::vector<Wall> walls;
  std::vector<Pole> poles;

  // First surface hit by the ray from `origin` along unit `dir` within `max_range_m`.
  std::optional<RayHit> Cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m) const;
};

}  // namespace fleetslam::sim
