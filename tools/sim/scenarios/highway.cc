// highway: a motorway (dual carriageway, 3 x 3.75 m lanes each way, hard shoulders) with guardrails on both
// outer edges and in the median, an overpass, a noise barrier, sparse roadside planting, and traffic at
// 25-33 m/s in both directions. Two fleet cars: one in the middle lane, one overtaking it in the fast lane.
#include <cmath>
#include <utility>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

// Across one carriageway, from the median: 2 m of median half, 1 m left shoulder, three 3.75 m lanes, 2.5 m
// hard shoulder (widths as on German motorways, RAA).
constexpr double kMedianHalfM = 2.0, kLeftShoulderM = 1.0, kLaneM = 3.75, kHardShoulderM = 2.5;
constexpr double kCarriagewayM = kLeftShoulderM + 3 * kLaneM + kHardShoulderM;  // 14.75 m
// The median's double rail 0.6 m either side of the axis; the outer guardrails 1 m beyond the hard shoulders.
constexpr double kMedianRailM = 0.6, kOuterGuardrailM = 1.0;
double LaneCentre(int lane) { return kMedianHalfM + kLeftShoulderM + (lane - 0.5) * kLaneM; }  // lane 1 = fast

Path Axis() {
  Path h(Rigid2d({0.0, 0.0}, 0.0));
  h.Straight(1200).Arc(2000, 0.25).Straight(800).Arc(1500, -0.35).Straight(1500).Arc(3000, 0.15).Straight(1500);
  h.SetOpen();
  return h.WithTransitions(31.0);
}

// A point `lateral_m` to the left of the axis at `s_m`.
Vector2d AxisPoint(const Path& h, double s_m, double lateral_m) { return h.At(s_m).T_world_vehicle * Vector2d(0.0, lateral_m); }

}  // namespace

StatusOr<Scenario> Highway(ScenarioParams*) {
  Scenario s;
  s.name = "highway";
  s.description = "a dual carriageway with guardrails, an overpass and traffic both ways";
  s.duration_s = 150.0;
  s.origin = GeodeticPoint{48.3538, 11.7861, 450.0};
  const Path h = Axis(), back = h.Reversed();
  const double centre = kMedianHalfM + 0.5 * kCarriagewayM;
  // Each carriageway runs `centre` to the right of its own direction of the axis, so its left edge is on the
  // median: the median rail bounds it kMedianHalfM - kMedianRailM = 1.4 m beyond that edge, the outer
  // guardrail kOuterGuardrailM beyond the hard shoulder (right) edge.
  for (const auto& [axis, name] : {std::pair{h, "eastbound carriageway"}, std::pair{back, "westbound carriageway"}}) {
    Road r{axis.Offset(-centre), kCarriagewayM, false, name};
    r.boundary_setback_left_m = kMedianHalfM - kMedianRailM;
    r.boundary_setback_right_m = kOuterGuardrailM;
    s.roads.push_back(std::move(r));
  }
  World& w = s.world;
  build::LayoutRandom random(777);
  // Guardrails: 1 m beyond each hard shoulder, and a double rail in the median.
  for (std::size_t i = 0; i < 2; ++i) build::AddGuardrail(s.roads, i, -1, kOuterGuardrailM, &w);
  build::AddGuardrailAlong(SamplePath(h.Offset(kMedianRailM), 2.0), &w);
  build::AddGuardrailAlong(SamplePath(h.Offset(-kMedianRailM), 2.0), &w);
  // The overpass at s = 2200 m: piers in the median, abutments beyond the guardrails.
  for (double ds : {-4.0, 4.0}) w.poles.push_back({AxisPoint(h, 2200.0 + ds, 0.0), 0.45, 20.0, ObjectKind::kPier});
  for (double side : {-1.0, 1.0}) {
    build::AddWallsAlong({AxisPoint(h, 2190.0, side * 21.0), AxisPoint(h, 2210.0, side * 21.0)}, 20.0, 15.0,
                         ObjectKind::kBarrier, &w);
  }
  s.gnss_dropouts_s = {{62.0, 69.0}};  // under the bridge and re-acquiring
  // A noise barrier on the south side, sign gantry posts, emergency telephones, embankment bushes.
  Polyline barrier;
  for (double x = 3500.0; x <= 4300.0; x += 10.0) barrier.push_back(AxisPoint(h, x, -24.0));
  build::AddWallsAlong(barrier, 10.0, 12.0, ObjectKind::kBarrier, &w);
  for (double x = 600.0; x < 6400.0; x += 1000.0) {
    for (double side : {-1.0, 1.0}) w.poles.push_back({AxisPoint(h, x, side * 19.5), 0.3, 15.0, ObjectKind::kSign});
  }
  for (double x = 1000.0; x < 6400.0; x += 2000.0) w.poles.push_back({AxisPoint(h, x, -18.5), 0.15, 8.0, ObjectKind::kSign});
  for (double x = 0.0; x < 6475.0; x += 25.0) {
    for (double side : {-1.0, 1.0}) {
      if (!random.Chance(0.5)) continue;
      // One draw per statement: the order of a call's arguments is unspecified (this is gcc's).
      const double lateral_m = side * random.Uniform(22, 30);
      const double along_m = x + random.Uniform(0, 20);
      const double radius_m = random.Uniform(1.5, 3.0);
      w.vegetation.push_back({AxisPoint(h, along_m, lateral_m), radius_m, -8.0, 0.8});
    }
  }

  // Traffic keeps its lane at one speed per lane (nobody catches up with anybody in their lane).
  auto east = [&](int lane) { return h.Offset(-LaneCentre(lane)); };
  auto west = [&](int lane) { return back.Offset(-LaneCentre(lane)); };
  for (double x : {500.0, 900.0, 1500.0, 2300.0}) s.movers.push_back(build::MakeMover("truck", east(3), x, 25.0));
  for (double x : {0.0, 700.0, 1400.0}) s.movers.push_back(build::MakeMover("car", east(2), x, 29.0));
  for (double x : {100.0, 350.0, 800.0, 1300.0}) s.movers.push_back(build::MakeMover(x == 800.0 ? "van" : "car", east(1), x, 33.0));
  for (double x : {1000.0, 2000.0, 3000.0, 4200.0}) s.movers.push_back(build::MakeMover("car", west(1), x, 33.0));
  for (double x : {500.0, 1800.0, 3200.0, 4500.0}) s.movers.push_back(build::MakeMover("car", west(2), x, 29.0));
  for (double x : {800.0, 2600.0, 4000.0}) s.movers.push_back(build::MakeMover("truck", west(3), x, 25.0));

  s.vehicles = {build::MakeConstantSpeedVehicle(DefaultCarRig("highway-car-1"), east(2), 300.0, 29.0),
                // 100 m behind the fast lane's car at s = 100 m, overtaking highway-car-1 after about 75 s
                build::MakeConstantSpeedVehicle(DefaultCarRig("highway-car-2"), east(1), 0.0, 33.0)};
  return s;
}

}  // namespace fleetslam::sim::scenarios
