// demo-loop: a town block driven round by two cars (the demo and the end-to-end tests).
#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {

StatusOr<Scenario> DemoLoop(ScenarioParams*) {
  Scenario s;
  s.name = "demo-loop";
  s.description = "a town block (buildings, light poles, parked cars) driven round by two cars for 50 s";
  s.duration_s = 50.0;
  s.origin = GeodeticPoint{57.7089, 11.9746, 0.0};
  // Road centreline: a 120 m x 60 m rectangle with 15 m corner radii, counter-clockwise from (0, 0), the
  // middle of its south side: the cars start on a straight, which the corner transitions leave in place.
  Path loop(Rigid2d({0.0, 0.0}, 0.0));
  loop.Straight(60.0).Arc(15.0, kPi / 2);
  for (int side = 1; side < 4; ++side) loop.Straight(side % 2 == 0 ? 120.0 : 60.0).Arc(15.0, kPi / 2);
  loop.Straight(60.0);
  loop = loop.WithTransitions(10.0);  // clothoids into and out of the corners (path.h)
  s.roads.push_back({loop, 7.0, true, "block loop"});
  build::AddBlock(-66.0, 8.0, 66.0, 82.0, 22.0, 4.0, &s.world);     // the block inside the loop
  build::AddBlock(-85.0, -10.0, 85.0, 100.0, 30.0, 6.0, &s.world);  // the facades across the street
  for (double x = -55.0; x <= 55.0; x += 15.0) {
    s.world.poles.push_back({{x, 5.0}, 0.15, 5.0, ObjectKind::kLightPost});
    s.world.poles.push_back({{x + 7.0, 85.0}, 0.15, 5.0, ObjectKind::kLightPost});
  }
  for (double y = 20.0; y <= 70.0; y += 25.0) s.world.poles.push_back({{80.0, y}, 0.15, 5.0, ObjectKind::kLightPost});
  for (double x : {-30.0, -24.0, 20.0}) s.world.poles.push_back({{x, -6.0}, 1.0, 10.0, ObjectKind::kParkedCar});
  s.vehicles = {build::MakeConstantSpeedVehicle(DefaultCarRig("demo-car"), loop, 0.0, 10.0),
                build::MakeConstantSpeedVehicle(DefaultCarRig("demo-car-2"), loop, loop.length_m() / 2.0, 8.0)};
  return s;
}

}  // namespace fleetslam::sim::scenarios
