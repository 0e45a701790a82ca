// urban-loop: a town grid of 200 m x 150 m blocks with a roundabout and a park, driven by N cars along a
// 2.1 km route that passes every kind of junction; a lap takes about 4 minutes, so the default 480 s
// revisits everything (loop closures), and the cars meet each other's tracks from other streets.
#include <cmath>
#include <string>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/route.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

constexpr double kLaneOffsetM = 1.75;   // right-hand traffic, 3.5 m lanes
constexpr double kCornerRadiusM = 7.0;  // centreline radius at junction corners
const Vector2d kRoundabout(600.0, 150.0);
constexpr double kRingRadiusM = 14.0, kRingWidthM = 8.0, kEntryRadiusM = 12.0;

// The main route: round the outside by the roundabout, then through the middle of town (a figure of eight).
Path MainRoute() {
  return RouteBuilder({450.0, 0.0})
      .Corner({600.0, 0.0}, kCornerRadiusM)
      .Roundabout(kRoundabout, kRingRadiusM, kEntryRadiusM)
      .Corner({600.0, 300.0}, kCornerRadiusM)
      .Corner({0.0, 300.0}, kCornerRadiusM)
      .Corner({0.0, 0.0}, kCornerRadiusM)
      .Corner({200.0, 0.0}, kCornerRadiusM)
      .Corner({200.0, 150.0}, kCornerRadiusM)
      .Corner({400.0, 150.0}, kCornerRadiusM)
      .Corner({400.0, 0.0}, kCornerRadiusM)
      .Close()
      .WithTransitions(10.0);
}

// The main route the other way round (still counter-clockwise round the roundabout): oncoming traffic.
Path OncomingRoute() {
  return RouteBuilder({450.0, 0.0})
      .Corner({400.0, 0.0}, kCornerRadiusM)
      .Corner({400.0, 150.0}, kCornerRadiusM)
      .Corner({200.0, 150.0}, kCornerRadiusM)
      .Corner({200.0, 0.0}, kCornerRadiusM)
      .Corner({0.0, 0.0}, kCornerRadiusM)
      .Corner({0.0, 300.0}, kCornerRadiusM)
      .Corner({600.0, 300.0}, kCornerRadiusM)
      .Roundabout(kRoundabout, kRingRadiusM, kEntryRadiusM)
      .Corner({600.0, 0.0}, kCornerRadiusM)
      .Close()
      .WithTransitions(10.0);
}

// Round one block counter-clockwise (traffic of its own).
Path BlockRoute(double x0, double y0, double x1, double y1) {
  return RouteBuilder({0.5 * (x0 + x1), y0})
      .Corner({x1, y0}, kCornerRadiusM)
      .Corner({x1, y1}, kCornerRadiusM)
      .Corner({x0, y1}, kCornerRadiusM)
      .Corner({x0, y0}, kCornerRadiusM)
      .Close()
      .WithTransitions(10.0);
}

void AddRoads(Scenario* s) {
  const double ring_outer = kRingRadiusM + 0.5 * kRingWidthM;
  auto& r = s->roads;
  r.push_back(StraightRoad({-60.0, 0.0}, {660.0, 0.0}, 7.0, "south street"));
  r.push_back(StraightRoad({-60.0, 150.0}, {600.0 - ring_outer, 150.0}, 7.0, "middle street"));
  r.push_back(StraightRoad({600.0 + ring_outer, 150.0}, {700.0, 150.0}, 7.0, "east road"));
  r.push_back(StraightRoad({-60.0, 300.0}, {660.0, 300.0}, 11.0, "north street (parking both sides)"));
  r.push_back(StraightRoad({0.0, -60.0}, {0.0, 360.0}, 7.0, "west avenue"));
  r.push_back(StraightRoad({200.0, -60.0}, {200.0, 360.0}, 11.0, "second avenue (parking both sides)"));
  r.push_back(StraightRoad({400.0, -60.0}, {400.0, 360.0}, 7.0, "tree avenue"));
  r.push_back(StraightRoad({600.0, -60.0}, {600.0, 150.0 - ring_outer}, 7.0, "east avenue south"));
  r.push_back(StraightRoad({600.0, 150.0 + ring_outer}, {600.0, 360.0}, 7.0, "east avenue north"));
  Road ring;
  ring.centreline = Path(Rigid2d(kRoundabout + Vector2d(kRingRadiusM, 0.0), 0.5 * kPi));
  ring.centreline.Arc(kRingRadiusM, 2.0 * kPi);
  ring.width_m = kRingWidthM;
  ring.closed = true;
  ring.name = "roundabout";
  r.push_back(ring);
}

void AddTown(Scenario* s) {
  World& w = s->world;
  build::LayoutRandom random(20240501);
  const auto& roads = s->roads;
  for (std::size_t i = 0; i < roads.size(); ++i) {
    build::AddCurbs(roads, i, &w);
    if (roads[i].name == "roundabout") continue;
    const Pole light{{0, 0}, 0.12, 5.0, ObjectKind::kLightPost};
    build::AddPolesAlong(roads, i, +1, 0.6, 30.0, 5.0, light, 1.0, &random, &w);
    build::AddPolesAlong(roads, i, -1, 0.6, 30.0, 20.0, light, 1.0, &random, &w);
    const Pole sign{{0, 0}, 0.05, 8.0, ObjectKind::kSign};  // a metal plate on a thin post: strong when facing
    build::AddPolesAlong(roads, i, -1, 0.8, 75.0, 12.0, sign, 0.6, &random, &w);
  }
  // Parked cars in the parking strips of the 11 m streets, with gaps.
  for (std::size_t i = 0; i < roads.size(); ++i) {
    if (roads[i].width_m < 10.0) continue;
    for (int side : {+1, -1}) {
      for (const auto& line : RoadSideLines(roads, i, side, -1.1, 2.0)) {
        PlaceAlong(line, 6.5, 8.0, [&](const Vector2d& p, const Vector2d& t) {
          if (random.Chance(0.7)) build::AddBox(p, std::atan2(t.y(), t.x()), 4.5, 1.8, 10.0, ObjectKind::kParkedVehicle, &w);
        });
      }
    }
  }
  // Blocks: facades 3.5 m (a pavement) behind the curbs, alleys between buildings. The blocks by the
  // roundabout leave a plaza round it; [200, 400] x [150, 300] is a park.
  build::AddBlock(7.0, 7.0, 191.0, 143.0, 26.0, 5.0, &w);
  build::AddBlock(209.0, 7.0, 393.0, 143.0, 30.0, 4.0, &w);
  build::AddBlock(407.0, 7.0, 572.0, 143.0, 24.0, 6.0, &w);
  build::AddBlock(7.0, 157.0, 191.0, 291.0, 28.0, 5.0, &w);
  build::AddBlock(407.0, 157.0, 572.0, 291.0, 22.0, 5.0, &w);
  // Outside the grid: building rows along the outer streets.
  for (std::size_t i = 0; i < roads.size(); ++i) {
    const std::string& n = roads[i].name;
    if (n == "west avenue") build::AddBuildingsAlong(roads, i, +1, 3.5, 30.0, 14.0, 6.0, 0.9, &random, &w);
    if (n == "south street") build::AddBuildingsAlong(roads, i, -1, 3.5, 28.0, 14.0, 5.0, 0.9, &random, &w);
    if (n == "north street (parking both sides)") build::AddBuildingsAlong(roads, i, +1, 3.5, 32.0, 14.0, 6.0, 0.9, &random, &w);
    if (n == "east avenue south" || n == "east avenue north") build::AddBuildingsAlong(roads, i, -1, 3.5, 26.0, 14.0, 6.0, 0.9, &random, &w);
    if (n == "tree avenue") {
      const Pole tree{{0, 0}, 0.25, 2.0, ObjectKind::kTree};
      build::AddPolesAlong(roads, i, +1, 1.5, 12.0, 3.0, tree, 0.9, &random, &w);
      build::AddPolesAlong(roads, i, -1, 1.5, 12.0, 9.0, tree, 0.9, &random, &w);
    }
  }
  // The park: a hedge round it, scattered trees and bushes, a few benches' worth of nothing.
  for (double x = 212.0; x <= 388.0; x += 3.0) {
    w.vegetation.push_back({{x, 157.0}, 1.2, -8.0, 0.5});
    w.vegetation.push_back({{x, 293.0}, 1.2, -8.0, 0.5});
  }
  for (int k = 0; k < 60; ++k) {
    const double y = random.Uniform(165.0, 285.0);  // one draw per statement: argument order is unspecified
    const Vector2d p(random.Uniform(215.0, 385.0), y);
    if (random.Chance(0.6)) w.poles.push_back({p, random.Uniform(0.2, 0.4), 2.0, ObjectKind::kTree});
    else w.vegetation.push_back({p, random.Uniform(1.0, 2.5), -8.0, 0.6});
  }
  // The roundabout's island: bushes and a sign facing each entry.
  for (int k = 0; k < 8; ++k) {
    const double a = k * kPi / 4.0;
    w.vegetation.push_back({kRoundabout + 5.0 * Vector2d(std::cos(a), std::sin(a)), 2.5, -8.0, 0.6});
  }
  for (int k = 0; k < 4; ++k) {
    const double a = k * kPi / 2.0 + kPi / 4.0;
    w.poles.push_back({kRoundabout + 8.5 * Vector2d(std::cos(a), std::sin(a)), 0.05, 8.0, ObjectKind::kSign});
  }
}

void AddTraffic(Scenario* s) {
  const double d = s->duration_s;
  SpeedPlanOptions city;
  city.cruise_mps = 10.0;
  // Oncoming traffic on the main route, and cars lapping blocks in both directions.
  const Path oncoming = OncomingRoute().Offset(-kLaneOffsetM);
  for (int k = 0; k < 5; ++k) {
    s->movers.push_back(build::MakePlannedMover(k == 2 ? "bus" : "car", oncoming, 90.0 + 420.0 * k, city, d));
  }
  const Path blocks[] = {BlockRoute(0, 0, 200, 150), BlockRoute(200, 0, 400, 150),
                         BlockRoute(0, 150, 200, 300)};
  city.cruise_mps = 9.0;
  for (const Path& b : blocks) {
    const Path lane = b.Offset(-kLaneOffsetM), other = b.Reversed().Offset(-kLaneOffsetM);
    s->movers.push_back(build::MakePlannedMover("car", lane, 40.0, city, d));
    s->movers.push_back(build::MakePlannedMover("van", lane, 330.0, city, d));
    s->movers.push_back(build::MakePlannedMover("car", other, 200.0, city, d));
  }
  // A cyclist on the north street, pedestrians on crossings and pavements.
  const Path north = StraightRoad({-60.0, 300.0}, {660.0, 300.0}, 7.0).centreline;
  s->movers.push_back(build::MakeMover("cyclist", north.Offset(-3.0), 60.0, 5.0));
  const Vector2d crossings[][2] = {{{206.0, -8.0}, {206.0, 8.0}},   {{-8.0, 294.0}, {8.0, 294.0}},
                                   {{394.0, 160.0}, {394.0, 140.0}}, {{590.0, 292.0}, {610.0, 292.0}},
                                   {{100.0, 145.0}, {100.0, 155.0}}, {{4.5, 40.0}, {4.5, 110.0}},
                                   {{300.0, 4.5}, {360.0, 4.5}},     {{193.0, 200.0}, {193.0, 260.0}}};
  double phase = 0.0;
  for (const auto& c : crossings) {
    s->movers.push_back(build::MakePedestrian(c[0], c[1], phase, 1.3));
    phase += 7.0;
  }
}

}  // namespace

StatusOr<Scenario> UrbanLoop(ScenarioParams* params) {
  const auto vehicles = params->Int("vehicles", 2, 1, 64);
  if (!vehicles.ok()) return vehicles.status();
  Scenario s;
  s.name = "urban-loop";
  s.description = "a town grid with a roundabout and a park, a 2.1 km route driven twice";
  s.duration_s = 480.0;
  s.origin = GeodeticPoint{48.1374, 11.5755, 520.0};
  s.gnss_dropouts_s = {{120.0, 135.0}, {300.0, 312.0}};  // urban canyons
  AddRoads(&s);
  AddTown(&s);
  AddTraffic(&s);
  const Path lane = MainRoute().Offset(-kLaneOffsetM);
  SpeedPlanOptions plan;
  plan.cruise_mps = 11.0;  // 40 km/h
  for (int i = 0; i < *vehicles; ++i) {
    const double start = lane.length_m() * i / *vehicles;
    s.vehicles.push_back(build::MakeVehicle(DefaultCarRig("urban-car-" + std::to_string(i + 1)), lane, start, plan, s.duration_s));
  }
  return s;
}

}  // namespace fleetslam::sim::scenarios
