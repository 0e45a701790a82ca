#include "tools/sim/lidar_model.h"

#include <cmath>
#include <limits>

namespace fleetslam::sim {
namespace {

// The nearest t > 0 at which o + t d (3D, d a unit vector) crosses the vertical face over segment a-b
// between the heights of `band`.
void CastFace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              const HeightBand& band, double* best_t) {
  const Eigen::Vector2d e = b - a;
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denom) < 1e-12) return;
  const Eigen::Vector2d ao = a - o.head<2>();
  const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;
  const double u = (ao.x() * d.y() - ao.y() * d.x()) / denom;
  if (t <= 0.0 || t >= *best_t || u < 0.0 || u > 1.0) return;
  const double z = o.z() + t * d.z();
  if (z >= band.bottom_m && z <= band.top_m) *best_t = t;
}

void CastCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Pole& p, double* best_t) {
  const Eigen::Vector2d d2 = d.head<2>();
  const double a = d2.squaredNorm();
  if (a < 1e-12) return;
  const Eigen::Vector2d oc = o.head<2>() - p.center_m;
  const double b = oc.dot(d2);
  const double c = oc.squaredNorm() - p.radius_m * p.radius_m;
  const double disc = b * b - a * c;
  if (disc < 0.0) return;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t <= 0.0 || t >= *best_t) return;
  const HeightBand band = ObjectHeightM(p.kind);
  const double z = o.z() + t * d.z();
  if (z >= band.bottom_m && z <= band.top_m) *best_t = t;
}

}  // namespace

HeightBand ObjectHeightM(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kBuilding: return {0.0, 8.0};
    case ObjectKind::kGuardrail: return {0.5, 0.8};
    case ObjectKind::kCurb: return {0.0, 0.12};
    case ObjectKind::kFence: return {0.0, 1.8};
    case ObjectKind::kParkedVehicle: return {0.0, 1.8};
    case ObjectKind::kBarrier: return {0.0, 1.0};
    case ObjectKind::kLightPost: return {0.0, 6.0};
    case ObjectKind::kSign: return {0.0, 2.5};
    case ObjectKind::kGuardrailPost: return {0.0, 0.75};
    case ObjectKind::kFencePost: return {0.0, 1.8};
    case ObjectKind::kDelineator: return {0.0, 1.0};
    case ObjectKind::kTree: return {0.0, 4.0};
    case ObjectKind::kBollard: return {0.0, 1.0};
    case ObjectKind::kPier: return {0.0, 5.0};
    case ObjectKind::kParkedCar: return {0.0, 1.5};
  }
  return {0.0, 1.0};
}

PointCloud SimulateLidarSweep(const PointCloudMount& mount, const LidarModel& model, const Rigid2d& T_world_vehicle,
                              const World& world, const std::vector<MovingBox>& movers, Random* random) {
  PointCloud cloud;
  cloud.sensor_id = mount.sensor_id;
  Eigen::Isometry3d T_world_vehicle_3d = Eigen::Isometry3d::Identity();
  T_world_vehicle_3d.translation() << T_world_vehicle.translation(), 0.0;
  T_world_vehicle_3d.rotate(Eigen::AngleAxisd(T_world_vehicle.yaw_rad(), Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d T_world_sensor = T_world_vehicle_3d * mount.T_vehicle_sensor;
  const Eigen::Vector3d o = T_world_sensor.translation();
  const HeightBand mover_band{0.0, 1.6};
  for (int i = 0; i < model.beams; ++i) {
    const double a = -0.5 * model.fov_rad + model.fov_rad * i / std::max(1, model.beams - 1);
    const Eigen::Vector3d u(std::cos(a), std::sin(a), 0.0);  // sensor frame
    const Eigen::Vector3d d = T_world_sensor.linear() * u;
    double t = mount.max_range_m;
    if (d.z() < -1e-9) t = std::min(t, -o.z() / d.z());  // the ground
    for (const Wall& w : world.walls) CastFace(o, d, w.a_m, w.b_m, ObjectHeightM(w.kind), &t);
    for (const Pole& p : world.poles) CastCylinder(o, d, p, &t);
    for (const MovingBox& m : movers) {
      for (int k = 0; k < 4; ++k) CastFace(o, d, m.corners_m[k], m.corners_m[(k + 1) % 4], mover_band, &t);
    }
    if (t >= mount.max_range_m) continue;  // nothing within range
    const double r = t + random->Normal(model.range_noise_m);
    if (r <= 0.0) continue;
    cloud.points_m.push_back((r * u).cast<float>());
  }
  return cloud;
}

}  // namespace fleetslam::sim
