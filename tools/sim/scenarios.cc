// Scenario definitions. Each is a world, vehicles with rigs and paths, and a duration.
#include <cmath>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/simulator.h"

namespace fleetslam::sim {
namespace {

// Building facades along the edges of an axis-aligned rectangle, `facade_m` long with `gap_m` alleys.
void AddBlock(double x0, double y0, double x1, double y1, double facade_m, double gap_m, World* world) {
  const Eigen::Vector2d corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d a = corners[e], b = corners[(e + 1) % 4];
    const double len = (b - a).norm();
    const Eigen::Vector2d dir = (b - a) / len;
    for (double s = 0.0; s < len; s += facade_m + gap_m) {
      world->walls.push_back({a + s * dir, a + std::min(s + facade_m, len) * dir, 12.0});
    }
  }
}

Scenario DemoLoop() {
  Scenario s;
  s.name = "demo-loop";
  s.description = "a town block (buildings, light poles, parked cars) driven round by two cars for 50 s";
  s.duration_s = 50.0;
  s.origin = GeodeticOrigin{57.7089, 11.9746, 0.0};
  // Road centreline: a 120 m x 60 m rectangle with 15 m corner radii, counter-clockwise from (0, 0).
  Path loop(Rigid2d({0.0, 0.0}, 0.0));
  for (int side = 0; side < 4; ++side) loop.Straight(side % 2 == 0 ? 120.0 : 60.0).Arc(15.0, kPi / 2);
  AddBlock(-6.0, 8.0, 126.0, 82.0, 22.0, 4.0, &s.world);     // the block inside the loop
  AddBlock(-25.0, -10.0, 145.0, 100.0, 30.0, 6.0, &s.world);  // the facades across the street
  for (double x = 5.0; x <= 115.0; x += 15.0) {
    s.world.poles.push_back({{x, 5.0}, 0.15, 5.0});
    s.world.poles.push_back({{x + 7.0, 85.0}, 0.15, 5.0});
  }
  for (double y = 20.0; y <= 70.0; y += 25.0) s.world.poles.push_back({{140.0, y}, 0.15, 5.0});
  for (double x : {30.0, 36.0, 80.0}) s.world.poles.push_back({{x, -6.0}, 1.0, 10.0});  // parked cars
  SimVehicle a{DefaultCarRig("demo-car"), loop, 0.0, 10.0};
  SimVehicle b{DefaultCarRig("demo-car-2"), loop, loop.length_m() / 2.0, 8.0};
  s.vehicles = {a, b};
  return s;
}

}  // namespace

std::vector<ScenarioInfo> ListScenarios() { return {{"demo-loop", DemoLoop().description}}; }

StatusOr<Scenario> MakeScenario(const std::string& name) {
  if (name == "demo-loop") return DemoLoop();
  std::string known;
  for (const auto& s : ListScenarios()) known += (known.empty() ? "" : ", ") + s.name;
  return NotFound("scenario \"" + name + "\" does not exist (available: " + known + ")");
}

}  // namespace fleetslam::sim
