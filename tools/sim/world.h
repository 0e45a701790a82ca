// The static world the simulator's radars see: wall segments (building facades, guardrail rails, curbs,
// fences, the sides of parked vehicles), round objects (light posts, signs, guardrail posts, trees,
// bollards) and vegetation (bushes and hedges, seen as diffuse low-RCS clutter). Moving road users are in
// simulator.h. World frame, metres.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace fleetslam::sim {

// What a static object is; the truth file names it ("wall_kinds", "pole_kinds").
enum class ObjectKind {
  kBuilding,
  kGuardrail,      // the rail: a long metal beam, specular (strong only near normal incidence)
  kCurb,           // 10-15 cm high kerb stone: weak, seen from the radar's 0.5 m mount only up close
  kFence,          // wire mesh / palisade: weak but dense
  kParkedVehicle,  // the sides of a parked car, truck, bus or trailer
  kBarrier,        // concrete barrier, bridge abutment, bus shelter
  kLightPost,
  kSign,
  kGuardrailPost,  // the steel posts holding a guardrail, every 2 m or so
  kFencePost,
  kDelineator,     // roadside reflector posts (rural roads)
  kTree,
  kBollard,
  kPier,           // bridge pier
  kParkedCar,      // a parked car seen as one strong point (the demo's simplification)
};
const char* ObjectKindName(ObjectKind kind);

struct Wall {
  Eigen::Vector2d a_m, b_m;
  double rcs_dbsm = 10.0;
  ObjectKind kind = ObjectKind::kBuilding;
};

struct Pole {
  Eigen::Vector2d center_m;
  double radius_m = 0.15;
  double rcs_dbsm = 5.0;
  ObjectKind kind = ObjectKind::kLightPost;
};

// A bush, hedge section or tree crown: many small scatterers (leaves, twigs) that return weak, flickering
// detections from anywhere inside the disc rather than one stable point.
struct Vegetation {
  Eigen::Vector2d center_m;
  double radius_m = 1.5;
  double rcs_dbsm = -8.0;
  double detections_per_scan = 0.4;  // expected returns per radar cycle when in view at close range
};

struct RayHit {
  double range_m = 0.0;
  double rcs_dbsm = 0.0;
  double incidence_cos = 1.0;  // |cos| of the angle between the ray and the surface normal
};

struct World {
  std::vector<Wall> walls;
  std::vector<Pole> poles;
  std::vector<Vegetation> vegetation;

  // First surface (wall or pole) hit by the ray from `origin` along unit `dir` within `max_range_m`.
  std::optional<RayHit> Cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m) const;
  // The same against walls only (poles are point targets to the radar model, see simulator.cc).
  std::optional<RayHit> CastWalls(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m) const;
  // The objects within `radius_m` of `center_m` (any part of a wall), for casting many rays from one place.
  World Near(const Eigen::Vector2d& center_m, double radius_m) const;
};

}  // namespace fleetslam::sim
