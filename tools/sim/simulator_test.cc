#include "tools/sim/simulator.h"

#include <gtest/gtest.h>

#include "core/common/math.h"
#include "core/config/vehicle_config.h"
#include "core/sensor/message_validation.h"
#include "tools/sim/default_rig.h"

namespace fleetslam::sim {
namespace {

TEST(PathTest, ClosedLoopReturnsToTheStart) {
  Path loop(Rigid2d({0.0, 0.0}, 0.0));
  for (int i = 0; i < 4; ++i) loop.Straight(100.0).Arc(10.0, kPi / 2);
  EXPECT_NEAR(loop.length_m(), 400.0 + 2 * kPi * 10.0, 1e-9);
  const auto end = loop.At(loop.length_m() - 1e-9).T_world_vehicle;
  EXPECT_NEAR(end.translation().norm(), 0.0, 1e-6);
  const auto corner = loop.At(100.0 + 2.5 * kPi).T_world_vehicle;  // half way round the first bend (arc length 5 pi)
  EXPECT_NEAR(corner.yaw_rad(), kPi / 4, 1e-9);
}

TEST(WorldTest, CastsAgainstWallsAndPoles) {
  World w;
  w.walls.push_back({{10.0, -5.0}, {10.0, 5.0}, 10.0});
  w.poles.push_back({{5.0, 0.0}, 0.5, 5.0});
  auto hit = w.Cast({0, 0}, {1, 0}, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 4.5, 1e-9);
  hit = w.Cast({0, 2}, {1, 0}, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 10.0, 1e-9);
  EXPECT_FALSE(w.Cast({0, 2}, {-1, 0}, 100.0).has_value());
}

class DemoLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto s = MakeScenario("demo-loop");
    ASSERT_TRUE(s.ok());
    s->duration_s = 5.0;
    scenario_ = new Scenario(*s);
    output_ = new SimOutput(Simulate(*scenario_, 1));
  }
  static void TearDownTestSuite() {
    delete output_;
    delete scenario_;
  }
  static Scenario* scenario_;
  static SimOutput* output_;
};
Scenario* DemoLoopTest::scenario_ = nullptr;
SimOutput* DemoLoopTest::output_ = nullptr;

TEST_F(DemoLoopTest, EveryMessageIsValidForItsRigAndInTimeOrder) {
  ASSERT_GT(output_->records.size(), 1000u);
  int64_t last = 0;
  for (const auto& r : output_->records) {
    const auto& rig = r.vehicle_id == "demo-car" ? scenario_->vehicles[0].vehicle.rig : scenario_->vehicles[1].vehicle.rig;
    const Status s = ValidateSensorMessage(rig, r.message, MessageLimits{});
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_GE(r.message.stamp_ns, last);
    last = r.message.stamp_ns;
  }
}

TEST_F(DemoLoopTest, StaticTargetsHaveTheRangeRateOfTheMovingRadar) {
  // The front radar moves straight ahead at 10 m/s on the first straight: a static target at azimuth a has
  // range rate -10 cos(a) (seed 003 eq. 4.15). Clutter (a few per scan) is excluded by a loose gate.
  int checked = 0, consistent = 0;
  for (const auto& r : output_->records) {
    if (r.vehicle_id != "demo-car") continue;
    const auto* scan = std::get_if<RadarScan>(&r.message.payload);
    if (!scan || scan->sensor_id != "front") continue;
    for (const auto& d : scan->detections) {
      ++checked;
      if (std::abs(*d.range_rate_mps + 10.0 * std::cos(d.azimuth_rad)) < 0.5) ++consistent;
    }
  }
  ASSERT_GT(checked, 100);
  EXPECT_GT(static_cast<double>(consistent) / checked, 0.9);
}

TEST_F(DemoLoopTest, DetectionsPerCycleStayWithinTheSensorLimit) {
  for (const auto& r : output_->records) {
    if (const auto* scan = std::get_if<RadarScan>(&r.message.payload)) {
      EXPECT_LE(scan->detections.size(), scan->sensor_id == "front" ? 250u : 64u);
    }
  }
}

TEST_F(DemoLoopTest, SameSeedSameOutputOtherSeedOtherOutput) {
  const SimOutput again = Simulate(*scenario_, 1);
  const SimOutput other = Simulate(*scenario_, 2);
  ASSERT_EQ(again.records.size(), output_->records.size());
  auto first_range = [](const SimOutput& o) {
    for (const auto& r : o.records) {
      if (const auto* s = std::get_if<RadarScan>(&r.message.payload); s && !s->detections.empty()) {
        return s->detections[0].range_m;
      }
    }
    return -1.0;
  };
  EXPECT_EQ(first_range(again), first_range(*output_));
  EXPECT_NE(first_range(other), first_range(*output_));
}

TEST(DefaultRigTest, MatchesTheShippedVehicleFile) {
  const auto file = LoadVehicleYaml("config/vehicles/demo-car.yaml");
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  const auto rig = DefaultCarRig("demo-car");
  ASSERT_EQ(file->rig.radars.size(), rig.rig.radars.size());
  for (std::size_t i = 0; i < rig.rig.radars.size(); ++i) {
    const auto &a = file->rig.radars[i], &b = rig.rig.radars[i];
    EXPECT_EQ(a.sensor_id, b.sensor_id);
    EXPECT_EQ(a.model, b.model);
    EXPECT_TRUE(a.T_vehicle_sensor.isApprox(b.T_vehicle_sensor, 1e-9)) << a.sensor_id;
    EXPECT_DOUBLE_EQ(a.azimuth_fov_rad, b.azimuth_fov_rad);
    EXPECT_DOUBLE_EQ(a.max_range_m, b.max_range_m);
    EXPECT_DOUBLE_EQ(a.cycle_time_s, b.cycle_time_s);
  }
}

TEST(DefaultRigTest, TheTiltedLidarMatchesTheShippedVehicleFile) {
  const auto file = LoadVehicleYaml("config/vehicles/demo-car-lidar.yaml");
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  VehicleDescription rig = DefaultCarRig("demo-car-lidar");
  AddTiltedLidar(true, &rig);
  ASSERT_EQ(file->rig.radars.size(), rig.rig.radars.size());
  ASSERT_EQ(file->rig.point_clouds.size(), 1u);
  ASSERT_EQ(rig.rig.point_clouds.size(), 1u);
  const auto &a = file->rig.point_clouds[0], &b = rig.rig.point_clouds[0];
  EXPECT_EQ(a.sensor_id, b.sensor_id);
  EXPECT_TRUE(a.T_vehicle_sensor.isApprox(b.T_vehicle_sensor, 1e-9));
  EXPECT_DOUBLE_EQ(a.max_range_m, b.max_range_m);
  ASSERT_TRUE(a.synthetic_scan && b.synthetic_scan);
  EXPECT_TRUE(*a.synthetic_scan == *b.synthetic_scan);
}

TEST(SimulatorLidarTest, LidarIsOffByDefaultAndLidar1AddsCloudsToTheFirstVehicleOnly) {
  const auto plain = MakeScenario("demo-loop");
  ASSERT_TRUE(plain.ok());
  for (const auto& v : plain->vehicles) EXPECT_TRUE(v.vehicle.rig.point_clouds.empty());
  auto with = MakeScenario("demo-loop:lidar=1");
  ASSERT_TRUE(with.ok()) << with.status().ToString();
  ASSERT_EQ(with->vehicles[0].vehicle.rig.point_clouds.size(), 1u);
  EXPECT_TRUE(with->vehicles[0].vehicle.rig.point_clouds[0].synthetic_scan.has_value());
  for (std::size_t i = 1; i < with->vehicles.size(); ++i) EXPECT_TRUE(with->vehicles[i].vehicle.rig.point_clouds.empty());
  const auto octomap_only = MakeScenario("demo-loop:lidar=1,synthetic_scan=0");
  ASSERT_TRUE(octomap_only.ok());
  EXPECT_FALSE(octomap_only->vehicles[0].vehicle.rig.point_clouds[0].synthetic_scan.has_value());
  EXPECT_NE(MakeScenario("demo-loop:synthetic_scan=0").status().message().find("needs lidar=1"), std::string::npos);
  EXPECT_FALSE(MakeScenario("demo-loop:lidar=2").ok());

  // The radars' data are the same with and without the lidar (its noise has its own random stream).
  with->duration_s = 3.0;
  Scenario without = *plain;
  without.duration_s = 3.0;
  const SimOutput a = Simulate(without, 5), b = Simulate(*with, 5);
  std::vector<const RadarScan*> radar_a, radar_b;
  std::size_t clouds = 0;
  for (const auto& r : a.records) {
    if (const auto* s = std::get_if<RadarScan>(&r.message.payload)) radar_a.push_back(s);
  }
  for (const auto& r : b.records) {
    if (const auto* s = std::get_if<RadarScan>(&r.message.payload)) radar_b.push_back(s);
    if (std::holds_alternative<PointCloud>(r.message.payload)) {
      EXPECT_EQ(r.vehicle_id, with->vehicles[0].vehicle.vehicle_id);
      ++clouds;
    }
  }
  EXPECT_EQ(clouds, 75u);  // 25 Hz over 3 s: t = 0.007, 0.047, ..., 2.967 s
  ASSERT_EQ(radar_a.size(), radar_b.size());
  for (std::size_t i = 0; i < radar_a.size(); ++i) {
    ASSERT_EQ(radar_a[i]->detections.size(), radar_b[i]->detections.size());
    for (std::size_t k = 0; k < radar_a[i]->detections.size(); ++k) {
      EXPECT_EQ(radar_a[i]->detections[k].range_m, radar_b[i]->detections[k].range_m);
    }
  }
}

}  // namespace
}  // namespace fleetslam::sim
