// convoy: seed 001 section 5.5.1 - three vehicles follow each other on a single-lane campus road (NUS,
// left-hand traffic, 40 km/h limit); the front one (the "second leader") brakes hard to a stop and the
// others stop behind it. The followers drive the leader's speeds 2 s and 4 s later with an 8 m standstill
// gap, so they keep 24 m apart at 8 m/s. The truth's relative_poses are the map-merging ground truth of
// seed 001 section 4.2 / Table 1.
#include <cmath>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/route.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

constexpr double kLaneOffsetM = 1.625;  // 3.25 m lanes, keep left
constexpr double kCruiseMps = 8.0;
constexpr double kTimeGapS = 2.0, kStandstillGapM = 8.0;

Path CampusLoop() {
  return RouteBuilder({0.0, 0.0})
      .Corner({250.0, 0.0}, 40.0)
      .Corner({330.0, 120.0}, 60.0)
      .Corner({260.0, 260.0}, 50.0)
      .Corner({60.0, 300.0}, 80.0)
      .Corner({-60.0, 180.0}, 40.0)
      .Corner({-100.0, 0.0}, 45.0)
      .Close()
      .WithTransitions(kCruiseMps);
}

// The front car: cruise, brake at 4 m/s^2 at t = 60 s, stand 8 s, pull away at 1.2 m/s^2.
double LeaderSpeed(double t) {
  constexpr double kBrakeS = 60.0, kDecel = 4.0, kStandS = 8.0, kAccel = 1.2;
  const double stop_s = kBrakeS + kCruiseMps / kDecel, go_s = stop_s + kStandS;
  if (t < kBrakeS) return kCruiseMps;
  if (t < stop_s) return kCruiseMps - kDecel * (t - kBrakeS);
  if (t < go_s) return 0.0;
  return std::min(kCruiseMps, kAccel * (t - go_s));
}

}  // namespace

StatusOr<Scenario> Convoy(ScenarioParams*) {
  Scenario s;
  s.name = "convoy";
  s.description = "three cars in convoy on a single-lane campus road; the front car stops suddenly";
  s.duration_s = 150.0;
  s.origin = GeodeticPoint{1.2966, 103.7764, 20.0};  // NUS, Singapore
  const Path loop = CampusLoop();
  s.roads.push_back({loop, 6.5, true, "campus loop"});
  // Two side roads to faculty car parks (T-junctions: they start at the loop's edge).
  const Rigid2d j1 = loop.At(120.0).T_world_vehicle, j2 = loop.At(700.0).T_world_vehicle;
  s.roads.push_back(StraightRoad(j1 * Vector2d(0.0, -3.25), j1 * Vector2d(0.0, -80.0), 6.0, "car park road"));
  s.roads.push_back(StraightRoad(j2 * Vector2d(0.0, 3.25), j2 * Vector2d(0.0, 60.0), 6.0, "faculty road"));
  World& w = s.world;
  build::LayoutRandom random(1001);
  for (std::size_t i = 0; i < s.roads.size(); ++i) build::AddCurbs(s.roads, i, &w);
  const Pole tree{{0, 0}, 0.35, 3.0, ObjectKind::kTree}, light{{0, 0}, 0.12, 5.0, ObjectKind::kLightPost};
  build::AddPolesAlong(s.roads, 0, -1, 2.0, 15.0, 5.0, tree, 0.8, &random, &w);   // rain trees outside the loop
  build::AddPolesAlong(s.roads, 0, +1, 0.6, 35.0, 10.0, light, 1.0, &random, &w);  // lights on the inside
  build::AddBuildingsAlong(s.roads, 0, -1, 12.0, 40.0, 20.0, 25.0, 0.7, &random, &w);
  build::AddBuildingsAlong(s.roads, 0, +1, 30.0, 50.0, 25.0, 60.0, 0.5, &random, &w);
  build::AddVegetationAlong(s.roads, 0, +1, 3.0, 20.0, 1.5, 0.5, &random, &w);
  // A covered walkway (columns every 4 m) along the first straight, and a bus shelter.
  for (double x = 30.0; x <= 200.0; x += 4.0) w.poles.push_back({{x, 7.5}, 0.15, 5.0, ObjectKind::kBollard});
  build::AddWallsAlong({{150.0, -7.0}, {162.0, -7.0}}, 12.0, 10.0, ObjectKind::kBarrier, &w);
  build::AddWallsAlong({{150.0, -7.0}, {150.0, -8.5}}, 2.0, 10.0, ObjectKind::kBarrier, &w);
  for (int k = 0; k < 5; ++k) {
    const Rigid2d T = j1 * Rigid2d({-6.0 - 2.6 * k, -45.0}, 0.0);  // cars parked by the car park road
    build::AddBox(T.translation(), T.yaw_rad() + 0.5 * kPi, 4.5, 1.8, 10.0, ObjectKind::kParkedVehicle, &w);
  }

  // Oncoming traffic in the other lane: cars, the campus shuttle bus, a cyclist; pedestrians crossing.
  const Path ours = loop.Offset(kLaneOffsetM), theirs = loop.Reversed().Offset(kLaneOffsetM);
  SpeedPlanOptions campus;
  campus.cruise_mps = 9.0;
  for (double x : {200.0, 500.0, 900.0}) s.movers.push_back(build::MakePlannedMover("car", theirs, x, campus, s.duration_s));
  campus.cruise_mps = 7.0;
  s.movers.push_back(build::MakePlannedMover("bus", theirs, 700.0, campus, s.duration_s));
  s.movers.push_back(build::MakeMover("cyclist", loop.Reversed().Offset(2.9), 300.0, 4.5));
  for (double x : {100.0, 400.0, 800.0}) {
    const Rigid2d T = loop.At(x).T_world_vehicle;
    s.movers.push_back(build::MakePedestrian(T * Vector2d(0.0, -5.0), T * Vector2d(0.0, 5.0), 3.0 * x / 100.0, 1.3));
  }

  // The convoy: convoy-1 in front (the "second leader"), convoy-2, and convoy-3 (the ego vehicle).
  const SpeedProfile leader = SpeedProfile::FromSpeedFunction(LeaderSpeed, s.duration_s + 1.0);
  const double lead_start_m = 60.0;
  for (int k = 0; k < 3; ++k) {
    SimVehicle v;
    v.vehicle = DefaultCarRig("convoy-" + std::to_string(k + 1));
    v.path = ours;
    v.start_s_m = lead_start_m - k * (kStandstillGapM + kCruiseMps * kTimeGapS);
    v.speed_mps = kCruiseMps;
    v.profile = leader.Delayed(k * kTimeGapS);
    s.vehicles.push_back(v);
  }
  return s;
}

}  // namespace fleetslam::sim::scenarios
