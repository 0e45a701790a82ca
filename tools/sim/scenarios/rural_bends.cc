// rural-bends: seed 000's failure case (section 4, Fig. 8): a two-lane country road without lane markings
// or curbs whose bends (radii 50-300 m) defeat a straight-line boundary model, with only sparse roadside
// evidence - reflector posts with gaps, scattered trees and bushes, a fence along a field, a farm - and
// the odd oncoming car and tractor.
#include <cmath>
#include <tuple>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

constexpr double kRoadWidthM = 6.0;  // two 3 m lanes, no markings, gravel verges
constexpr double kLaneOffsetM = 1.5;
constexpr double kDelineatorM = 0.75;  // the reflector-post line beyond each edge: what bounds the road for a radar

Path Centreline() {
  Path p(Rigid2d({0.0, 0.0}, 0.0));
  p.Straight(150).Arc(300, 0.6).Straight(80).Arc(120, -1.0).Straight(40).Arc(50, 1.3).Straight(60).Arc(80, -1.1);
  p.Straight(150).Arc(200, 0.8).Arc(60, -1.4).Straight(120).Arc(150, 0.9).Straight(100).Arc(250, -0.7);
  p.Straight(200).Arc(90, 1.2).Straight(900);  // long enough that nobody reaches the end within 140 s
  p.SetOpen();
  return p.WithTransitions(22.0);
}

}  // namespace

StatusOr<Scenario> RuralBends(ScenarioParams*) {
  Scenario s;
  s.name = "rural-bends";
  s.description = "a rural road with bends of 50-300 m radius and sparse roadside evidence";
  s.duration_s = 140.0;
  s.origin = GeodeticPoint{30.5928, 114.3055, 30.0};
  const Path road = Centreline();
  Road county{road, kRoadWidthM, false, "county road"};
  county.boundary_setback_left_m = county.boundary_setback_right_m = kDelineatorM;
  s.roads.push_back(std::move(county));
  World& w = s.world;
  build::LayoutRandom random(42000);
  // Reflector posts every 50 m, 0.75 m off the edge, about a third missing (weak plastic posts, ~0 dBsm).
  const Pole delineator{{0, 0}, 0.05, 0.0, ObjectKind::kDelineator};
  build::AddPolesAlong(s.roads, 0, +1, kDelineatorM, 50.0, 0.0, delineator, 0.65, &random, &w);
  build::AddPolesAlong(s.roads, 0, -1, kDelineatorM, 50.0, 25.0, delineator, 0.65, &random, &w);
  // Scattered trees 3-8 m off, bushes 2-6 m off.
  for (int side : {+1, -1}) {
    for (double x = random.Uniform(0, 40); x < road.length_m(); x += random.Uniform(25.0, 70.0)) {
      if (!random.Chance(0.45)) continue;
      const Vector2d p = road.At(x).T_world_vehicle * Vector2d(0.0, side * (0.5 * kRoadWidthM + random.Uniform(3.0, 8.0)));
      w.poles.push_back({p, random.Uniform(0.15, 0.35), 2.0, ObjectKind::kTree});
    }
    build::AddVegetationAlong(s.roads, 0, side, 2.0, 30.0, 1.5, 0.4, &random, &w);
  }
  // A guardrail only on the outside of the sharpest bend (R = 50 m from s = 570 m, turning left: the right side).
  {
    Polyline rail;
    for (double x = 565.0; x <= 640.0; x += 2.0) rail.push_back(road.At(x).T_world_vehicle * Vector2d(0.0, -(0.5 * kRoadWidthM + 1.0)));
    build::AddGuardrailAlong(rail, &w);
  }
  // A wooden fence along a field (weak: -6 dBsm), a farmhouse and a barn set back from the road.
  {
    Polyline fence;
    for (double x = 1000.0; x <= 1250.0; x += 5.0) fence.push_back(road.At(x).T_world_vehicle * Vector2d(0.0, 0.5 * kRoadWidthM + 6.0));
    build::AddWallsAlong(fence, 5.0, -6.0, ObjectKind::kFence, &w);
  }
  for (const auto& [x, lateral, yaw] : {std::tuple{700.0, 35.0, 0.3}, std::tuple{760.0, 45.0, 0.3}, std::tuple{1700.0, -40.0, -0.5}}) {
    const Rigid2d T = road.At(x).T_world_vehicle;
    build::AddBox(T * Vector2d(0.0, lateral), T.yaw_rad() + yaw, 18.0, 10.0, 12.0, ObjectKind::kBuilding, &w);
  }

  // Oncoming traffic: cars slowing for the bends, a tractor; a car 90 m ahead in the same lane.
  const Path lane = road.Offset(-kLaneOffsetM), oncoming = road.Reversed().Offset(-kLaneOffsetM);
  SpeedPlanOptions country;
  country.cruise_mps = 22.0;  // 80 km/h
  country.max_lateral_accel_mps2 = 2.5;
  for (double x : {300.0, 900.0, 1500.0, 2000.0}) s.movers.push_back(build::MakePlannedMover("car", oncoming, x, country, s.duration_s));
  s.movers.push_back(build::MakeMover("tractor", oncoming, 1200.0, 7.0));
  s.movers.push_back(build::MakePlannedMover("car", lane, 110.0, country, s.duration_s));

  s.vehicles = {build::MakeVehicle(DefaultCarRig("rural-car"), lane, 20.0, country, s.duration_s)};
  return s;
}

}  // namespace fleetslam::sim::scenarios
