// GetMergedView and the engine's warnings on the real engine with simulated vehicles
// (tools/sim/testing/warning_scenarios.h).
// The follower's merged view must hold the car hidden by the truck with the truck as its source, the truck
// itself, and name the third car as left out; its warnings, with the fleet and alone, the hidden car only in the
// first; and a listener must get the warnings of a car closing on a slow one as they arise and clear.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include "core/engine/fleet_engine.h"
#include "tools/sim/testing/warning_scenarios.h"
#include "tools/sim/simulator.h"

namespace fleetslam {
namespace {

using namespace std::chrono_literals;

// Records what the engine assesses for listeners that want warnings.
class WarningRecorder : public EngineListener {
 public:
  void OnPose(const PoseEvent&) override {}
  void OnMap(const MapEvent&) override {}
  bool WantsWarnings() const override { return true; }
  void OnWarnings(const WarningEvent& e) override {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back(e);
  }
  std::vector<WarningEvent> Of(const std::string& ego) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<WarningEvent> out;
    for (const WarningEvent& e : events_) {
      if (e.ego_vehicle_id == ego) out.push_back(e);
    }
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<WarningEvent> events_;
};

void Drive(const sim::Scenario& scenario, FleetEngine* engine) {
  const sim::SimOutput drive = sim::Simulate(scenario, 1);
  for (const auto& v : scenario.vehicles) ASSERT_TRUE(engine->RegisterVehicle(v.vehicle, scenario.origin).ok());
  for (const auto& r : drive.records) engine->Accept(r.vehicle_id, r.message, Backpressure::kWait);
  for (const auto& v : scenario.vehicles) ASSERT_TRUE(engine->WaitProcessed(v.vehicle.vehicle_id, 120s).ok());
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
  const sim::Scenario scenario = testing::HiddenCarAhead();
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

  // The engine's periodic assessment: with the fleet, and with the ego's radars alone.
  const auto event = engine.AssessWarnings("a");
  ASSERT_TRUE(event.ok()) << event.status().ToString();
  EXPECT_EQ(event->map_id, "default");
  EXPECT_FALSE(event->changed) << "set by the engine's monitor only";
  bool assessed_hidden = false;
  for (const CollisionWarning& w : event->cooperative.warnings) {
    const MergedObject& o = event->cooperative.objects.at(w.object_index);
    assessed_hidden = assessed_hidden ||
                      (w.source_vehicle_id == "b" && !o.is_vehicle && w.occluded_from_ego && o.T_ego_object.x_m() > 45.0);
  }
  EXPECT_TRUE(assessed_hidden) << "the car ahead of the truck, which only the truck sees, is in the ego's corridor";
  ASSERT_FALSE(event->own_sensors.warnings.empty()) << "the truck, tracked by the ego's own radars";
  for (const CollisionWarning& w : event->own_sensors.warnings) {
    EXPECT_EQ(w.source_vehicle_id, "a") << "the ego's radars alone";
    EXPECT_LT(event->own_sensors.objects.at(w.object_index).T_ego_object.x_m(), 40.0) << "the hidden car is not seen";
  }
  EXPECT_EQ(engine.AssessWarnings("c").status().code(), StatusCode::kFailedPrecondition) << "in its own frame";
  EXPECT_EQ(engine.AssessWarnings("nobody").status().code(), StatusCode::kNotFound);
  // The car in its own frame has no place in the map: no view of its own.
  EXPECT_EQ(engine.GetMergedView("c", 100.0).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace fleetslam

namespace fleetslam {
namespace {

TEST(MergedViewFleetTest, ListenersGetTheWarningsAsTheyAriseAndClear) {
  const sim::Scenario scenario = testing::SlowCarAhead();
  FleetEngine engine{EngineOptions{}};
  WarningRecorder recorder;
  engine.AddListener(&recorder);
  Drive(scenario, &engine);
  engine.RemoveListener(&recorder);
  const std::vector<WarningEvent> events = recorder.Of("a");
  ASSERT_GT(events.size(), 50u) << "every 0.1 s once the ego is in its map's frame (about 8 s of 17 s)";
  const auto trajectory = engine.GetTrajectory("a");
  ASSERT_TRUE(trajectory.ok() && !trajectory->empty());
  const int64_t start_ns = trajectory->front().stamp_ns;
  const double interval_s = EngineOptions{}.merged_view.warning_interval_s;
  for (std::size_t k = 1; k < events.size(); ++k) {
    EXPECT_GE(events[k].stamp_ns - events[k - 1].stamp_ns, static_cast<int64_t>(interval_s * 1e9) - 1);
  }
  // The first WARNING: TTC < 2 s or the gap under the safe gap (7 m/s closing: 19.25 m), about 10.9 s in.
  const WarningEvent* first_warning = nullptr;
  const WarningEvent* cleared = nullptr;
  for (const WarningEvent& e : events) {
    if (!first_warning && e.cooperative.level() == WarningLevel::kWarning) first_warning = &e;
    if (first_warning && !cleared && e.changed && e.cooperative.level() == WarningLevel::kNone) cleared = &e;
  }
  ASSERT_NE(first_warning, nullptr);
  EXPECT_TRUE(first_warning->changed);
  const double warned_at_s = static_cast<double>(first_warning->stamp_ns - start_ns) * 1e-9;
  EXPECT_GT(warned_at_s, 9.5);
  EXPECT_LT(warned_at_s, 12.0);
  EXPECT_EQ(first_warning->own_sensors.level(), WarningLevel::kWarning) << "the ego's own radars see the car";
  const CollisionWarning& w = first_warning->cooperative.warnings.front();
  EXPECT_EQ(w.source_vehicle_id, "a");
  EXPECT_NEAR(w.closing_speed_mps, 7.0, 1.5);
  EXPECT_FALSE(w.occluded_from_ego);
  EXPECT_NEAR(first_warning->cooperative.objects.at(w.object_index).T_ego_object.x_m(), 101.4 - 2.3 - 7.0 * warned_at_s, 2.0)
      << "the radar's track of the car is its rear face (its centre 1.4 m ahead of its path point, 4.6 m long)";
  // Once the car is behind (the ego drove through it), the all-clear is a change too.
  ASSERT_NE(cleared, nullptr);
  EXPECT_TRUE(cleared->cooperative.warnings.empty() || cleared->cooperative.level() == WarningLevel::kNone);
  std::size_t changes = 0;
  for (const WarningEvent& e : events) changes += e.changed ? 1 : 0;
  EXPECT_LT(changes, events.size() / 4) << "only changes are changes";
}

}  // namespace
}  // namespace fleetslam
