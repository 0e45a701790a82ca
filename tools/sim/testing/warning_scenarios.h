// Small simulated scenes for the merged view and its warnings (tests/merged_view_fleet_test.cc,
// tests/e2e_warnings_test.cc). HiddenCarAhead: a car ("a") follows a truck ("b") 25 m ahead at 10 m/s on a straight
// road between two walls; a car 20 m ahead of the truck is hidden from the follower by it. A third car ("c")
// without GNSS (in its own frame: the map's root is GNSS-placed) drives a parallel road.
#pragma once

#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/simulator.h"

namespace fleetslam::testing {

inline sim::Scenario HiddenCarAhead() {
  sim::Scenario s;
  s.name = "hidden-car-ahead";
  s.duration_s = 20.0;
  s.origin = GeodeticPoint{57.7089, 11.9746, 0.0};
  const sim::Path lane = sim::Path(Rigid2d({0.0, 0.0}, 0.0)).Straight(600.0).SetOpen();
  const sim::Path side_road = sim::Path(Rigid2d({0.0, 40.0}, 0.0)).Straight(600.0).SetOpen();
  for (const double y : {-6.0, 6.0, 34.0, 46.0}) {
    sim::build::AddWallsAlong({{-50.0, y}, {650.0, y}}, 10.0, 10.0, sim::ObjectKind::kBarrier, &s.world);
  }
  for (double x = -40.0; x < 650.0; x += 15.0) {
    s.world.poles.push_back({{x, 4.5}, 0.12, 5.0, sim::ObjectKind::kLightPost});
  }
  s.vehicles.push_back(sim::build::MakeConstantSpeedVehicle(sim::DefaultCarRig("a"), lane, 0.0, 10.0));
  sim::SimVehicle truck = sim::build::MakeConstantSpeedVehicle(sim::DefaultCarRig("b"), lane, 25.0, 10.0);
  sim::build::UseTruckBody(&truck);
  s.vehicles.push_back(truck);
  sim::SimVehicle own = sim::build::MakeConstantSpeedVehicle(sim::DefaultCarRig("c"), side_road, 0.0, 10.0);
  own.gnss = false;
  s.vehicles.push_back(own);
  s.movers.push_back(sim::build::MakeMover("car", lane, 25.0 + 7.2 + 20.0, 10.0));
  return s;
}

// One car on the road between the walls: the ego ("a", 10 m/s) closes on a slow car (3 m/s) 100 m ahead, which its
// own radars see; it passes through it (the simulator has no collisions) after about 14 s. The ego is in its
// map's frame from about 8 s (GNSS alignment: 80 m of travel), before the warning is due (TTC 3 s at 10.6 s).
inline sim::Scenario SlowCarAhead() {
  sim::Scenario s = HiddenCarAhead();
  s.name = "slow-car-ahead";
  s.duration_s = 17.0;
  const sim::Path lane = sim::Path(Rigid2d({0.0, 0.0}, 0.0)).Straight(600.0).SetOpen();
  s.vehicles.resize(1);
  s.movers = {sim::build::MakeMover("car", lane, 100.0, 3.0)};
  return s;
}

}  // namespace fleetslam::testing
