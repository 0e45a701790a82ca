#include "tools/sim/world.h"

#include <algorithm>
#include <cmath>

namespace fleetslam::sim {
namespace {

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double len2 = e.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (a + u * e - p).norm();
}

}  // namespace

const char* ObjectKindName(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kBuilding: return "building";
    case ObjectKind::kGuardrail: return "guardrail";
    case ObjectKind::kCurb: return "curb";
    case ObjectKind::kFence: return "fence";
    case ObjectKind::kParkedVehicle: return "parked_vehicle";
    case ObjectKind::kBarrier: return "barrier";
    case ObjectKind::kLightPost: return "light_post";
    case ObjectKind::kSign: return "sign";
    case ObjectKind::kGuardrailPost: return "guardrail_post";
    case ObjectKind::kFencePost: return "fence_post";
    case ObjectKind::kDelineator: return "delineator";
    case ObjectKind::kTree: return "tree";
    case ObjectKind::kBollard: return "bollard";
    case ObjectKind::kPier: return "pier";
    case ObjectKind::kParkedCar: return "parked_car";
  }
  return "unknown";
}

std::optional<RayHit> World::CastWalls(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_range_m) const {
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
  return best;
}

std::optional<RayHit> World::Cast(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_range_m) const {
  std::optional<RayHit> best = CastWalls(o, d, max_range_m);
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

World World::Near(const Eigen::Vector2d& c, double radius_m) const {
  World near;
  for (const Wall& w : walls) {
    if (SegmentDistance(c, w.a_m, w.b_m) <= radius_m) near.walls.push_back(w);
  }
  for (const Pole& p : poles) {
    if ((p.center_m - c).norm() <= radius_m + p.radius_m) near.poles.push_back(p);
  }
  for (const Vegetation& v : vegetation) {
    if ((v.center_m - c).norm() <= radius_m + v.radius_m) near.vegetation.push_back(v);
  }
  return near;
}

}  // namespace fleetslam::sim
