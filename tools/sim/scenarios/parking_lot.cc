// parking-lot: seed 003's test track (section 3.4, Fig. 3.5). Area 1: a small parking lot full of trucks,
// buses and trailers in rows, with light posts, fences and signs, lapped twice so the same objects are seen
// again and again; area 2: a sparse service road with few objects, the hard case for localisation; then
// back into area 1 (a large loop closure). The vehicle is seed 003's truck with four side / rear SRRs.
#include <cmath>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/route.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

constexpr double kAisleWidthM = 14.0;  // room for a truck to swing into a bay
constexpr double kLotCornerM = 8.0;

// A row of parked trucks, buses and trailers side by side along x, noses at `nose_y` pointing `facing`
// (+1: +y, -1: -y), with the irregular gaps of a real lot (seed 003: "space between parked trucks").
void AddRow(double x0, double x1, double nose_y, int facing, build::LayoutRandom* random, World* w) {
  double x = x0;
  while (true) {
    const double width = random->Uniform() < 0.3 ? 2.55 : 2.5;
    const double length = random->Uniform(10.0, 12.0);  // rigid trucks, city buses, short trailers
    if (x + width > x1) break;
    if (random->Chance(0.85)) {
      const Vector2d center(x + 0.5 * width, nose_y - facing * 0.5 * length);
      build::AddBox(center, 0.5 * kPi, length, width, 15.0, ObjectKind::kParkedVehicle, w);
    }
    x += width + random->Uniform(1.2, 4.0);
  }
}

Path ServiceRoad() {
  return RouteBuilder({135.0, 0.0})
      .Corner({160.0, 0.0}, 30.0)
      .Corner({360.0, -150.0}, 20.0)
      .Corner({-8.0, -150.0}, 15.0)
      .Finish({-8.0, -7.0})
      .WithTransitions(7.0);
}

// Two laps of area 1, out along the service road through area 2, back into area 1 for a third lap.
Path TruckRoute() {
  RouteBuilder r({20.0, 0.0});
  for (int lap = 0; lap < 2; ++lap) {
    r.Corner({128.0, 0.0}, kLotCornerM).Corner({128.0, 40.0}, kLotCornerM).Corner({-8.0, 40.0}, kLotCornerM);
    r.Corner({-8.0, 0.0}, kLotCornerM);
  }
  r.Corner({160.0, 0.0}, 30.0).Corner({360.0, -150.0}, 20.0).Corner({-8.0, -150.0}, 15.0).Corner({-8.0, 0.0}, kLotCornerM);
  r.Corner({128.0, 0.0}, kLotCornerM).Corner({128.0, 40.0}, kLotCornerM).Corner({-8.0, 40.0}, kLotCornerM);
  r.Corner({-8.0, 0.0}, kLotCornerM);
  return r.Finish({60.0, 0.0}).WithTransitions(7.0);
}

void AddArea1(Scenario* s, build::LayoutRandom* random) {
  World& w = s->world;
  AddRow(2.0, 118.0, 7.5, -1, random, &w);    // double row, noses to the south aisle ...
  AddRow(2.0, 118.0, 32.5, +1, random, &w);   // ... and to the north aisle, back to back
  AddRow(2.0, 118.0, -7.5, +1, random, &w);   // south row
  AddRow(2.0, 118.0, 47.5, -1, random, &w);   // north row
  for (double x = 12.0; x <= 108.0; x += 24.0) w.poles.push_back({{x, 20.0}, 0.12, 5.0, ObjectKind::kLightPost});
  for (double x = 0.0; x <= 120.0; x += 30.0) {
    w.poles.push_back({{x, -24.0}, 0.12, 5.0, ObjectKind::kLightPost});
    w.poles.push_back({{x, 64.0}, 0.12, 5.0, ObjectKind::kLightPost});
  }
  for (const Vector2d& p : {Vector2d(-1.5, 8.0), Vector2d(121.5, 32.0), Vector2d(-1.5, 48.5), Vector2d(121.5, -8.0)}) {
    w.poles.push_back({p, 0.05, 8.0, ObjectKind::kSign});
  }
  // The perimeter fence, with gates where the service road leaves (east) and comes back (south-west).
  build::AddFenceAlong({{145.0, 6.0}, {145.0, 68.0}, {-25.0, 68.0}, {-25.0, -28.0}, {-12.0, -28.0}}, &w);
  build::AddFenceAlong({{-4.0, -28.0}, {145.0, -28.0}, {145.0, -6.0}}, &w);
  build::AddBox({60.0, 85.0}, 0.0, 100.0, 20.0, 12.0, ObjectKind::kBuilding, &w);  // the workshop
}

// Area 2: few objects - posts far apart, a stretch of fence, a lay-by with two trailers, a shed, trees.
void AddArea2(Scenario* s, build::LayoutRandom* random) {
  World& w = s->world;
  const std::size_t road = s->roads.size() - 1;
  const Pole light{{0, 0}, 0.12, 5.0, ObjectKind::kLightPost};
  build::AddPolesAlong(s->roads, road, -1, 1.5, 60.0, 40.0, light, 0.8, random, &w);
  build::AddFenceAlong({{200.0, -40.0}, {280.0, -100.0}}, &w);
  build::AddBox({262.0, -68.0}, -0.6435, 13.6, 2.6, 15.0, ObjectKind::kParkedVehicle, &w);
  build::AddBox({290.0, -89.0}, -0.6435, 13.6, 2.6, 15.0, ObjectKind::kParkedVehicle, &w);
  build::AddBox({375.0, -175.0}, 0.3, 6.0, 4.0, 12.0, ObjectKind::kBuilding, &w);
  for (double x = 40.0; x <= 320.0; x += random->Uniform(35.0, 70.0)) {
    w.poles.push_back({{x, -158.0 - random->Uniform(0.0, 6.0)}, 0.3, 2.0, ObjectKind::kTree});
  }
  build::AddVegetationAlong(s->roads, road, +1, 4.0, 40.0, 1.5, 0.4, random, &w);
}

}  // namespace

StatusOr<Scenario> ParkingLot(ScenarioParams*) {
  Scenario s;
  s.name = "parking-lot";
  s.description = "seed 003's parking lot: rows of trucks, light posts, fences, revisits; then a sparse area";
  s.duration_s = 320.0;
  s.origin = GeodeticPoint{59.1767, 17.6453, 20.0};  // Sodertalje
  s.roads.push_back(StraightRoad({-15.0, 0.0}, {135.0, 0.0}, kAisleWidthM, "south aisle"));
  s.roads.push_back(StraightRoad({-15.0, 40.0}, {135.0, 40.0}, kAisleWidthM, "north aisle"));
  s.roads.push_back(StraightRoad({-8.0, -7.0}, {-8.0, 47.0}, kAisleWidthM, "west cross aisle"));
  s.roads.push_back(StraightRoad({128.0, -7.0}, {128.0, 47.0}, kAisleWidthM, "east cross aisle"));
  Road service;
  service.centreline = ServiceRoad();
  service.width_m = 7.0;
  service.name = "service road (area 2)";
  s.roads.push_back(service);
  build::LayoutRandom random(3003);
  AddArea1(&s, &random);
  AddArea2(&s, &random);
  // A few people walking between the trucks, and a van going the other way round.
  s.movers.push_back(build::MakePedestrian({30.0, 34.0}, {90.0, 34.0}, 0.0, 1.2));
  s.movers.push_back(build::MakePedestrian({-20.0, -20.0}, {-20.0, 60.0}, 15.0, 1.4));
  SpeedPlanOptions lot;
  lot.cruise_mps = 5.0;
  const Path van_loop = RouteBuilder({60.0, 40.0})
                            .Corner({128.0, 40.0}, kLotCornerM)
                            .Corner({128.0, 0.0}, kLotCornerM)
                            .Corner({-8.0, 0.0}, kLotCornerM)
                            .Corner({-8.0, 40.0}, kLotCornerM)
                            .Close()
                            .WithTransitions(lot.cruise_mps)
                            .Offset(-1.75);  // clockwise round the double row (the truck laps it anticlockwise)
  s.movers.push_back(build::MakePlannedMover("van", van_loop, 0.0, lot, s.duration_s));

  SpeedPlanOptions truck;
  truck.cruise_mps = 7.0;
  truck.max_lateral_accel_mps2 = 1.5;
  truck.max_accel_mps2 = 0.8;
  truck.max_decel_mps2 = 1.5;
  truck.initial_speed_mps = 0.0;  // starts from standstill
  SimVehicle v = build::MakeVehicle(SeedTruckRig("astator"), TruckRoute().Offset(-1.75), 0.0, truck, s.duration_s);
  build::UseTruckBody(&v);
  s.vehicles = {v};
  return s;
}

}  // namespace fleetslam::sim::scenarios
