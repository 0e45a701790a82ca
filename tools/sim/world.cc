#include "tools/sim/world.h"

#include <cmath>

namespace fleetslam::sim {

std::optional<RayHit> World::Cast(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_range_m) const {
  std::optional<RayHit> best;
  for (const Wall& w : walls) {
    const Eigen::Vector2d e = w.b_m - w.a_m;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d ao = w.a_m - o;
    const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;  // along the ray
    const double u = (ao.x() * d.y() - ao.y() * d.x()) / denom;  // along the wall
    if (t <= 0.0 || t > max_range_m || u < 0.0 || u > 1.0) continue;
    if (best && t >= best->range_m) continue;
    const Eigen::Vector2d normal = Eigen::Vector2d(-e.y(), e.x()).normalized();
    best = RayHit{t, w.rcs_dbsm, std::abs(normal.dot(d))};
  }
  for (const Pole& p : poles) {
    const Eigen::Vector2d oc = o - p.center_m;
    const double b = oc.dot(d);
    const double c = oc.squaredNorm() - p.radius_m * p.radius_m;
    const double disc = b * b - c;
    if (disc < 0.0) continue;
    const double t = -b - std::sqrt(disc);
    if (t <= 0.0 || t > max_range_m || (best && t >= best->range_m)) continue;
    best = RayHit{t, p.rcs_dbsm, 1.0};
  }
  return best;
}

}  // namespace fleetslam::sim
