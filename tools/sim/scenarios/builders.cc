#include "tools/sim/scenarios/builders.h"

#include <algorithm>
#include <cmath>

#include "core/common/math.h"

namespace fleetslam::sim::build {
namespace {

// Body sizes and RCS of road users (RCS: typical 77 GHz values, a pedestrian about -8 dBsm, a car 10).
struct Body {
  double length_m, width_m, rcs_dbsm;
};
Body BodyOf(const std::string& kind) {
  if (kind == "truck") return {16.5, 2.55, 20.0};  // tractor and semi-trailer
  if (kind == "bus") return {12.0, 2.55, 18.0};
  if (kind == "van") return {5.5, 2.0, 12.0};
  if (kind == "tractor") return {4.5, 2.4, 15.0};
  if (kind == "cyclist") return {1.8, 0.6, 0.0};
  if (kind == "pedestrian") return {0.5, 0.5, -8.0};
  return {4.5, 1.8, 10.0};  // car
}

Eigen::Vector2d Normal(const Eigen::Vector2d& tangent, int side) { return side * Eigen::Vector2d(-tangent.y(), tangent.x()); }

}  // namespace

double LayoutRandom::Uniform() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

void AddBlock(double x0, double y0, double x1, double y1, double facade_m, double gap_m, World* world) {
  const Eigen::Vector2d corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d a = corners[e], b = corners[(e + 1) % 4];
    const double len = (b - a).norm();
    const Eigen::Vector2d dir = (b - a) / len;
    for (double s = 0.0; s < len; s += facade_m + gap_m) {
      world->walls.push_back({a + s * dir, a + std::min(s + facade_m, len) * dir, 12.0, ObjectKind::kBuilding});
    }
  }
}

void AddBox(const Eigen::Vector2d& center_m, double yaw_rad, double length_m, double width_m, double rcs_dbsm,
            ObjectKind kind, World* world) {
  const Rigid2d T(center_m, yaw_rad);
  const double hl = 0.5 * length_m, hw = 0.5 * width_m;
  const Eigen::Vector2d c[4] = {T * Eigen::Vector2d(hl, hw), T * Eigen::Vector2d(-hl, hw), T * Eigen::Vector2d(-hl, -hw),
                                T * Eigen::Vector2d(hl, -hw)};
  for (int i = 0; i < 4; ++i) world->walls.push_back({c[i], c[(i + 1) % 4], rcs_dbsm, kind});
}

void AddWallsAlong(const Polyline& line, double segment_m, double rcs_dbsm, ObjectKind kind, World* world) {
  if (line.size() < 2) return;
  Eigen::Vector2d start = line[0];
  double run = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    run += (line[i] - line[i - 1]).norm();
    if (run + 1e-9 >= segment_m || i + 1 == line.size()) {
      world->walls.push_back({start, line[i], rcs_dbsm, kind});
      start = line[i];
      run = 0.0;
    }
  }
}

void AddCurbs(const std::vector<Road>& roads, std::size_t index, World* world) {
  // A kerb stone 10-15 cm high: a weak reflector (about -3 dBsm per patch) the radar sees only nearby.
  for (int side : {+1, -1}) {
    for (const auto& line : RoadSideLines(roads, index, side, 0.0, 2.0)) AddWallsAlong(line, 4.0, -3.0, ObjectKind::kCurb, world);
  }
}

void AddGuardrailAlong(const Polyline& line, World* world) {
  // W-beam rail (specular: strong only when seen square-on) on steel posts every 2 m (weak point targets that
  // make a guardrail a dense line of low-RCS detections even at grazing angles).
  AddWallsAlong(line, 4.0, 3.0, ObjectKind::kGuardrail, world);
  PlaceAlong(line, 2.0, 0.0, [&](const Eigen::Vector2d& p, const Eigen::Vector2d&) {
    world->poles.push_back({p, 0.08, 0.0, ObjectKind::kGuardrailPost});
  });
}

void AddFenceAlong(const Polyline& line, World* world) {
  AddWallsAlong(line, 3.0, -2.0, ObjectKind::kFence, world);
  PlaceAlong(line, 3.0, 0.0, [&](const Eigen::Vector2d& p, const Eigen::Vector2d&) {
    world->poles.push_back({p, 0.04, 2.0, ObjectKind::kFencePost});
  });
}

void AddGuardrail(const std::vector<Road>& roads, std::size_t index, int side, double outward_m, World* world) {
  for (const auto& line : RoadSideLines(roads, index, side, outward_m, 2.0)) AddGuardrailAlong(line, world);
}

void AddPolesAlong(const std::vector<Road>& roads, std::size_t index, int side, double outward_m, double spacing_m,
                   double phase_m, const Pole& pole, double keep, LayoutRandom* random, World* world) {
  for (const auto& line : RoadSideLines(roads, index, side, outward_m, 2.0)) {
    PlaceAlong(line, spacing_m, phase_m, [&](const Eigen::Vector2d& p, const Eigen::Vector2d&) {
      if (!random->Chance(keep)) return;
      Pole q = pole;
      q.center_m = p;
      world->poles.push_back(q);
    });
  }
}

void AddVegetationAlong(const std::vector<Road>& roads, std::size_t index, int side, double outward_m,
                        double spacing_m, double radius_m, double keep, LayoutRandom* random, World* world) {
  for (const auto& line : RoadSideLines(roads, index, side, outward_m + radius_m, 2.0)) {
    PlaceAlong(line, spacing_m, random->Uniform(0.0, spacing_m), [&](const Eigen::Vector2d& p, const Eigen::Vector2d& t) {
      if (!random->Chance(keep)) return;
      const double r = radius_m * random->Uniform(0.6, 1.3);
      world->vegetation.push_back({p + Normal(t, 1) * random->Uniform(-0.5, 0.5), r, -8.0, 0.4 * r});
    });
  }
}

void AddBuildingsAlong(const std::vector<Road>& roads, std::size_t index, int side, double setback_m,
                       double length_m, double depth_m, double gap_m, double keep, LayoutRandom* random, World* world) {
  for (const auto& line : RoadSideLines(roads, index, side, setback_m, 2.0)) {
    double run_m = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) run_m += (line[i + 1] - line[i]).norm();
    int k = 0;
    PlaceAlong(line, length_m + gap_m, 0.5 * (length_m + gap_m), [&](const Eigen::Vector2d& p, const Eigen::Vector2d& t) {
      const double s = (0.5 + k++) * (length_m + gap_m);
      if (s + 0.5 * length_m > run_m || !random->Chance(keep)) return;  // whole footprints only, clear of junctions
      // `side` is relative to the road's direction: +1 left. The footprint lies beyond the line.
      const Eigen::Vector2d out = Normal(t, side);
      AddBox(p + 0.5 * depth_m * out, std::atan2(t.y(), t.x()), length_m, depth_m, 12.0, ObjectKind::kBuilding, world);
    });
  }
}

Mover MakeMover(const std::string& kind, const Path& path, double start_s_m, double speed_mps) {
  const Body b = BodyOf(kind);
  Mover m;
  m.kind = kind;
  m.path = path;
  m.start_s_m = start_s_m;
  m.speed_mps = speed_mps;
  m.length_m = b.length_m;
  m.width_m = b.width_m;
  m.rcs_dbsm = b.rcs_dbsm;
  return m;
}

Mover MakePlannedMover(const std::string& kind, const Path& path, double start_s_m, const SpeedPlanOptions& plan,
                       double duration_s) {
  Mover m = MakeMover(kind, path, start_s_m, plan.cruise_mps);
  m.profile = PlanSpeed(path, start_s_m, plan, duration_s);
  return m;
}

Mover MakePedestrian(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double start_s_m, double speed_mps) {
  const Eigen::Vector2d d = b_m - a_m;
  Path there_and_back(Rigid2d(a_m, std::atan2(d.y(), d.x())));
  there_and_back.Straight(d.norm()).Arc(0.3, kPi).Straight(d.norm()).Arc(0.3, kPi);
  return MakeMover("pedestrian", there_and_back, start_s_m, speed_mps);
}

SimVehicle MakeConstantSpeedVehicle(VehicleDescription description, const Path& path, double start_s_m, double speed_mps) {
  SimVehicle v;
  v.vehicle = std::move(description);
  v.path = path;
  v.start_s_m = start_s_m;
  v.speed_mps = speed_mps;
  return v;
}

SimVehicle MakeVehicle(VehicleDescription description, const Path& path, double start_s_m,
                       const SpeedPlanOptions& plan, double duration_s) {
  SimVehicle v;
  v.vehicle = std::move(description);
  v.path = path;
  v.start_s_m = start_s_m;
  v.speed_mps = plan.cruise_mps;
  v.profile = PlanSpeed(path, start_s_m, plan, duration_s);
  return v;
}

void UseTruckBody(SimVehicle* vehicle) {
  vehicle->length_m = 7.2;
  vehicle->width_m = 2.55;
  vehicle->center_offset_m = 2.3;
  vehicle->rcs_dbsm = 20.0;
}

}  // namespace fleetslam::sim::build
