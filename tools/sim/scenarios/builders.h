// Pieces the scenarios are built from: buildings, parked vehicles, curbs, guardrails, posts, vegetation,
// road users, and the vehicles themselves. Dimensions are the usual European ones (lanes 3-3.75 m, curbs at
// the carriageway edge, guardrails 1 m beyond it with posts every 2 m, trucks 2.5 x 12 m).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/eval/boundary_metrics.h"
#include "tools/sim/road_network.h"
#include "tools/sim/simulator.h"
#include "tools/sim/speed_profile.h"

namespace fleetslam::sim::build {

// Deterministic layout randomness (the world does not change with the simulation seed).
class LayoutRandom {
 public:
  explicit LayoutRandom(uint64_t seed) : state_(seed) {}
  double Uniform();  // [0, 1), SplitMix64
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  bool Chance(double p) { return Uniform() < p; }

 private:
  uint64_t state_;
};

// Building facades along the edges of an axis-aligned rectangle, `facade_m` long with `gap_m` alleys.
void AddBlock(double x0, double y0, double x1, double y1, double facade_m, double gap_m, World* world);
// A closed box (its four sides), e.g. a parked truck or a building footprint, centred at `center_m`.
void AddBox(const Eigen::Vector2d& center_m, double yaw_rad, double length_m, double width_m, double rcs_dbsm,
            ObjectKind kind, World* world);
// Wall segments along a polyline, no longer than `segment_m` each.
void AddWallsAlong(const Polyline& line, double segment_m, double rcs_dbsm, ObjectKind kind, World* world);

// Curbs on both edges of roads[index] (cut at junctions, like the true boundaries).
void AddCurbs(const std::vector<Road>& roads, std::size_t index, World* world);
// A guardrail `outward_m` beyond one edge of roads[index]: a specular rail plus posts every 2 m.
void AddGuardrail(const std::vector<Road>& roads, std::size_t index, int side, double outward_m, World* world);
// A fence along a line: weak mesh panels on posts every 3 m.
void AddFenceAlong(const Polyline& line, World* world);
// A guardrail along an arbitrary line (a median).
void AddGuardrailAlong(const Polyline& line, World* world);
// Poles of one kind every `spacing_m` `outward_m` beyond one edge of roads[index]; each kept with
// probability `keep` (missing delineators, irregular trees).
void AddPolesAlong(const std::vector<Road>& roads, std::size_t index, int side, double outward_m, double spacing_m,
                   double phase_m, const Pole& pole, double keep, LayoutRandom* random, World* world);
// Bushes / hedge sections every `spacing_m` beyond one edge, with probability `keep`.
void AddVegetationAlong(const std::vector<Road>& roads, std::size_t index, int side, double outward_m,
                        double spacing_m, double radius_m, double keep, LayoutRandom* random, World* world);
// Building footprints `setback_m` beyond one edge of roads[index]: `length_m` along the road, `depth_m`
// deep, `gap_m` between them, each present with probability `keep`.
void AddBuildingsAlong(const std::vector<Road>& roads, std::size_t index, int side, double setback_m,
                       double length_m, double depth_m, double gap_m, double keep, LayoutRandom* random, World* world);

// A car, truck, bus, cyclist or pedestrian driving `path` at a constant speed.
Mover MakeMover(const std::string& kind, const Path& path, double start_s_m, double speed_mps);
// The same, slowing for bends like a driver (PlanSpeed).
Mover MakePlannedMover(const std::string& kind, const Path& path, double start_s_m, const SpeedPlanOptions& plan,
                       double duration_s);
// A pedestrian walking back and forth across a road (or along a pavement) between `a_m` and `b_m`.
Mover MakePedestrian(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double start_s_m, double speed_mps);

// A simulated vehicle on `path` at a constant speed.
SimVehicle MakeConstantSpeedVehicle(VehicleDescription description, const Path& path, double start_s_m, double speed_mps);
// A simulated vehicle on `path` whose speed is planned for `duration_s` (slows for bends).
SimVehicle MakeVehicle(VehicleDescription description, const Path& path, double start_s_m,
                       const SpeedPlanOptions& plan, double duration_s);
// Seed 003's truck as a body: a tractor unit, 7.2 x 2.55 m.
void UseTruckBody(SimVehicle* vehicle);

}  // namespace fleetslam::sim::build
