// crossing: two cars without GNSS meet from opposite directions on an 800 m street with two side streets.
// Each maps what the other has just driven through, so after they pass their maps overlap end to end: the
// relative pose between them can only come from the radar maps (map merging without a common frame).
#include <cmath>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

constexpr double kLaneOffsetM = 1.75;

Path Street() {
  Path p(Rigid2d({0.0, 0.0}, 0.0));
  p.Straight(300).Arc(150, 0.5).Straight(250).Arc(200, -0.4).Straight(150);
  p.SetOpen();
  return p.WithTransitions(11.0);
}

}  // namespace

StatusOr<Scenario> Crossing(ScenarioParams*) {
  Scenario s;
  s.name = "crossing";
  s.description = "two cars without GNSS meet from opposite directions";
  s.duration_s = 80.0;
  s.origin = GeodeticPoint{52.5200, 13.4050, 35.0};
  s.gnss = false;
  const Path street = Street();
  s.roads.push_back({street, 7.0, false, "high street"});
  const Rigid2d j1 = street.At(150.0).T_world_vehicle, j2 = street.At(600.0).T_world_vehicle;
  s.roads.push_back(StraightRoad(j1 * Vector2d(0.0, 3.5), j1 * Vector2d(0.0, 120.0), 7.0, "north side street"));
  s.roads.push_back(StraightRoad(j2 * Vector2d(0.0, -3.5), j2 * Vector2d(0.0, -120.0), 7.0, "south side street"));
  World& w = s.world;
  build::LayoutRandom random(8080);
  for (std::size_t i = 0; i < s.roads.size(); ++i) {
    build::AddCurbs(s.roads, i, &w);
    for (int side : {+1, -1}) {
      const double gap_m = random.Uniform(4.0, 8.0);  // one draw per statement: argument order is unspecified
      const double length_m = random.Uniform(22.0, 34.0);
      build::AddBuildingsAlong(s.roads, i, side, 3.5, length_m, 14.0, gap_m, 0.85, &random, &w);
      const Pole light{{0, 0}, 0.12, 5.0, ObjectKind::kLightPost};
      build::AddPolesAlong(s.roads, i, side, 0.6, 30.0, side > 0 ? 5.0 : 20.0, light, 1.0, &random, &w);
    }
  }
  for (double x : {140.0, 160.0, 590.0, 610.0}) {
    w.poles.push_back({street.At(x).T_world_vehicle * Vector2d(0.0, x < 300 ? -4.3 : 4.3), 0.05, 8.0, ObjectKind::kSign});
  }
  for (double x = 380.0; x < 520.0; x += 6.5) {  // parked cars in a lay-by along the bend, half the bays taken
    if (!random.Chance(0.5)) continue;
    const Rigid2d T = street.At(x).T_world_vehicle;
    build::AddBox(T * Vector2d(0.0, -4.6), T.yaw_rad(), 4.5, 1.8, 10.0, ObjectKind::kParkedVehicle, &w);  // lay-by
  }

  const Path east = street.Offset(-kLaneOffsetM), west = street.Reversed().Offset(-kLaneOffsetM);
  s.movers.push_back(build::MakeMover("van", s.roads[1].centreline.Offset(-kLaneOffsetM), 0.0, 6.0));  // parks at the end
  for (const double x : {250.0, 500.0, 700.0}) {
    const Rigid2d T = street.At(x).T_world_vehicle;
    s.movers.push_back(build::MakePedestrian(T * Vector2d(0.0, -5.0), T * Vector2d(0.0, 5.0), x / 50.0, 1.4));
  }
  SpeedPlanOptions town;
  town.cruise_mps = 11.0;
  town.initial_speed_mps = 0.0;
  SimVehicle a = build::MakeVehicle(DefaultCarRig("cross-east"), east, 20.0, town, s.duration_s);
  SimVehicle b = build::MakeVehicle(DefaultCarRig("cross-west"), west, 20.0, town, s.duration_s);
  a.gnss = b.gnss = false;
  s.vehicles = {a, b};
  return s;
}

}  // namespace fleetslam::sim::scenarios
