// GetMergedView on the real engine with simulated vehicles (tools/sim): a car follows a truck on a straight
// road between two walls; a car 20 m ahead of the truck is hidden from the follower by it. A third car without
// GNSS (in its own frame: the map's root is GNSS-placed) drives a parallel road. The follower's merged view
// must hold the hidden car with the truck as its source, the truck itself, and name the third car as left out.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>

#include "core/engine/fleet_engine.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/simulator.h"

namespace fleetslam {
namespace {

using namespace std::chrono_literals;

sim::Scenario HiddenCarAhead() {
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

const MergedObject* Nearest(const MergedView& view, const std::string& source, bool is_vehicle, double x_m) {
  const MergedObject* best = nullptr;
  for (const MergedObject& o : view.objects) {
    if (o.source_vehicle_id != source || o.is_vehicle != is_vehicle) continue;
    if (!best || std::abs(o.T_ego_object.x_m() - x_m) < std::abs(best->T_ego_object.x_m() - x_m)) best = &o;
  }
  return best;
}

TEST(MergedViewFleetTest, TheFollowerSeesTheCarHiddenBehindTheTruckThroughTheTruck) {
  const sim::Scenario scenario = HiddenCarAhead();
  const sim::SimOutput drive = sim::Simulate(scenario, 1);
  FleetEngine engine{EngineOptions{}};
  for (const auto& v : scenario.vehicles) ASSERT_TRUE(engine.RegisterVehicle(v.vehicle, scenario.origin).ok());
  for (const auto& r : drive.records) engine.Accept(r.vehicle_id, r.message, Backpressure::kWait);
  for (const auto& v : scenario.vehicles) ASSERT_TRUE(engine.WaitProcessed(v.vehicle.vehicle_id, 120s).ok());

  std::map<std::string, std::string> frame;
  for (const auto& s : engine.GetVehicleStatus()) frame[s.vehicle.vehicle_id] = s.merge.frame;
  ASSERT_EQ(frame["a"], "map");
  ASSERT_EQ(frame["b"], "map");
  ASSERT_EQ(frame["c"], "own") << "no GNSS in a GNSS-placed map: its own frame until merged";

  const auto view = engine.GetMergedView("a", 100.0);
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  for (const MergedObject& o : view->objects) {  // in the test's XML output (--gtest_output=xml)
    const std::string where = std::to_string(o.T_ego_object.x_m()) + " " + std::to_string(o.T_ego_object.y_m());
    RecordProperty(o.source_vehicle_id + "_" + std::to_string(o.object_id), where + " age " + std::to_string(o.age_s));
  }
  EXPECT_EQ(view->map_id, "default");
  const auto pose = engine.GetPose("a", nullptr);
  ASSERT_TRUE(pose.ok());
  EXPECT_EQ(view->stamp_ns, pose->stamp_ns);

  // The truck itself, 25 m ahead (its rear axle; the view puts its box 1.4 m further), seen by A's radar too.
  const MergedObject* truck = Nearest(*view, "b", /*is_vehicle=*/true, 26.4);
  ASSERT_NE(truck, nullptr);
  EXPECT_NEAR(truck->T_ego_object.x_m(), 26.4, 1.5);
  EXPECT_NEAR(truck->T_ego_object.y_m(), 0.0, 1.0);
  EXPECT_NEAR(truck->velocity_ego_mps.x(), 0.0 + 10.0, 1.0);
  EXPECT_TRUE(truck->seen_by_ego);

  // The hidden car: its box centre 52.2 m ahead of A, its rear face at 50 m, where the truck's radar sees it.
  const MergedObject* hidden = Nearest(*view, "b", /*is_vehicle=*/false, 51.0);
  ASSERT_NE(hidden, nullptr) << "the truck's track of the car ahead of it";
  EXPECT_NEAR(hidden->T_ego_object.x_m(), 51.0, 2.0);
  EXPECT_NEAR(hidden->T_ego_object.y_m(), 0.0, 1.5);
  EXPECT_FALSE(hidden->seen_by_ego);
  EXPECT_GE(hidden->age_s, 0.0);
  EXPECT_LE(hidden->age_s, MergedViewOptions{}.stale_horizon_s);
  EXPECT_GT(hidden->covariance_ego(0, 0), 0.0);
  EXPECT_GT(hidden->covariance_ego(2, 2), 0.0);
  // ... and A's own radars indeed have no track there.
  const Eigen::Vector2d hidden_world = view->T_world_ego * hidden->T_ego_object.translation();
  const auto a_objects = engine.GetDynamicObjects("a");
  ASSERT_TRUE(a_objects.ok());
  for (const WorldObject& o : *a_objects) {
    EXPECT_GT((o.T_world_object.translation() - hidden_world).norm(), 5.0) << "A sees the hidden car itself";
  }
  bool warned = false;
  for (const CollisionWarning& w : view->warnings) {
    if (w.source_vehicle_id == "b" && w.object_id == hidden->object_id) warned = w.occluded_from_ego;
  }
  EXPECT_TRUE(warned) << "the hidden car is assessed, occluded from the ego";

  // The car in its own frame is left out, saying why; the truck's live grid is fused with A's.
  ASSERT_EQ(view->left_out.size(), 1u);
  EXPECT_EQ(view->left_out[0].vehicle_id, "c");
  EXPECT_EQ(view->left_out[0].reason, LeftOutReason::kNotInMapFrame);
  EXPECT_EQ(view->left_out[0].detail, "not in the map frame: in its own frame, not merged yet");
  ASSERT_EQ(view->vehicles.size(), 2u);
  EXPECT_TRUE(view->vehicles[0].grid_fused);
  EXPECT_TRUE(view->vehicles[1].grid_fused);
  std::size_t occupied = 0;
  for (uint8_t c : view->grid.cells) occupied += c != kUnknownCell && c > 65 ? 1 : 0;
  EXPECT_GT(occupied, 200u) << "the walls";

  // B's view has A behind it, as an object whose source is A.
  const auto from_b = engine.GetMergedView("b", 100.0);
  ASSERT_TRUE(from_b.ok()) << from_b.status().ToString();
  const MergedObject* follower = Nearest(*from_b, "a", /*is_vehicle=*/true, -23.6);
  ASSERT_NE(follower, nullptr);
  EXPECT_NEAR(follower->T_ego_object.x_m(), -23.6, 1.5);

  // The car in its own frame has no place in the map: no view of its own.
  EXPECT_EQ(engine.GetMergedView("c", 100.0).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace fleetslam
