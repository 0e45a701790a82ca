// The radar model's physics, one scan at a time.
#include "tools/sim/radar_model.h"

#include <gtest/gtest.h>

#include "core/common/math.h"
#include "tools/sim/default_rig.h"

namespace fleetslam::sim {
namespace {

const RadarMount& Front() {
  static const VehicleDescription car = DefaultCarRig("test");
  return car.rig.radars[0];  // ARS 408 like, 120 m, 60 degrees
}
const RadarMount& SideSrr() {
  static const VehicleDescription car = DefaultCarRig("test");
  return car.rig.radars[1];  // Delphi SRR like
}

// Every detection of a static point seen from a moving radar has range rate -v_radar . u (seed 003
// eq. 4.14: -|v| cos(azimuth + mounting angle - direction of motion)).
TEST(RadarModelTest, StaticPointHasTheRangeRateOfTheMovingRadar) {
  World world;
  world.poles.push_back({{40.0, 6.0}, 0.1, 10.0, ObjectKind::kLightPost});
  for (const double heading : {0.0, 0.4, -0.3}) {
    const Rigid2d T_world_sensor({0.0, 0.0}, 0.1);
    const Eigen::Vector2d v(12.0 * std::cos(heading), 12.0 * std::sin(heading));  // not along the boresight
    const Eigen::Vector2d u = Eigen::Vector2d(40.0, 6.0).normalized();
    const double expected = -v.dot(u);
    RadarView view;
    view.world = &world;
    Random random(7);
    int matched = 0;
    double sum_error = 0.0;
    for (int scan = 0; scan < 300; ++scan) {
      for (const auto& d : SimulateRadarScan(Front(), T_world_sensor, v, view, &random).detections) {
        const double az_world = d.azimuth_rad + 0.1;
        const Eigen::Vector2d p = d.range_m * Eigen::Vector2d(std::cos(az_world), std::sin(az_world));
        if ((p - Eigen::Vector2d(40.0, 6.0)).norm() > 1.0) continue;  // clutter, ghosts
        ++matched;
        sum_error += *d.range_rate_mps - expected;
        EXPECT_NEAR(*d.range_rate_mps, expected, 5.0 * Front().range_rate_rms_mps);
        EXPECT_NEAR(d.azimuth_rad, std::atan2(6.0, 40.0) - 0.1, 5.0 * Front().azimuth_rms_rad);
      }
    }
    ASSERT_GT(matched, 50) << "the post should be seen in most scans";
    EXPECT_NEAR(sum_error / matched, 0.0, 0.03);
  }
}

TEST(RadarModelTest, MovingTargetsHaveTheRelativeRangeRate) {
  const Rigid2d T_world_sensor({0.0, 0.0}, 0.0);
  RadarView view;
  World empty;
  view.world = &empty;
  MovingBox car;  // 4.5 x 1.8 m, 30 m ahead, coming towards us at 15 m/s
  car.corners_m[0] = {32.25, 0.9};
  car.corners_m[1] = {27.75, 0.9};
  car.corners_m[2] = {27.75, -0.9};
  car.corners_m[3] = {32.25, -0.9};
  car.velocity_mps = {-15.0, 0.0};
  view.movers.push_back(car);
  Random random(3);
  int seen = 0;
  for (int scan = 0; scan < 100; ++scan) {
    for (const auto& d : SimulateRadarScan(Front(), T_world_sensor, {10.0, 0.0}, view, &random).detections) {
      const Eigen::Vector2d p = d.range_m * Eigen::Vector2d(std::cos(d.azimuth_rad), std::sin(d.azimuth_rad));
      if (std::abs(p.x() - 27.75) > 1.0 || std::abs(p.y()) > 1.2) continue;  // clutter, ghosts
      ++seen;
      EXPECT_NEAR(*d.range_rate_mps, -25.0 * std::cos(d.azimuth_rad), 0.6);
      ASSERT_TRUE(d.ars408.has_value());
      EXPECT_EQ(d.ars408->dyn_prop, 0u);  // moving
    }
  }
  EXPECT_GT(seen, 100);
}

TEST(RadarModelTest, DetectionsPerCycleStayWithinTheSensorLimitKeepingTheStrongest) {
  World world;  // a forest of posts: far more returns than either sensor reports
  for (double x = 2.0; x < 58.0; x += 1.0) {
    for (double y = -40.0; y <= 40.0; y += 1.0) world.poles.push_back({{x, y}, 0.05, 10.0, ObjectKind::kLightPost});
  }
  RadarView view;
  view.world = &world;
  Random random(11);
  for (const RadarMount* mount : {&Front(), &SideSrr()}) {
    const std::size_t limit = MaxDetectionsPerCycle(mount->model);
    EXPECT_EQ(limit, mount->model == RadarModel::kContinentalArs408 ? 250u : 64u);
    const Rigid2d T(Eigen::Vector2d::Zero(), mount == &Front() ? 0.0 : 0.0);
    for (int scan = 0; scan < 10; ++scan) {
      const RadarScan s = SimulateRadarScan(*mount, T, {5.0, 0.0}, view, &random);
      EXPECT_EQ(s.detections.size(), limit);
      double max_range = 0.0;
      for (const auto& d : s.detections) max_range = std::max(max_range, d.range_m);
      EXPECT_LT(max_range, 0.8 * mount->max_range_m);  // the far (weak) posts were dropped
    }
  }
}

TEST(RadarModelTest, CurbsDoNotHideWhatIsBehindThemButBuildingsDo) {
  World world;
  world.walls.push_back({{8.0, -30.0}, {8.0, 30.0}, -3.0, ObjectKind::kCurb});
  world.walls.push_back({{25.0, -30.0}, {25.0, 30.0}, 12.0, ObjectKind::kBuilding});
  world.poles.push_back({{40.0, 0.0}, 0.15, 10.0, ObjectKind::kLightPost});  // behind the building
  RadarView view;
  view.world = &world;
  Random random(5);
  int curb = 0, building = 0, hidden = 0;
  for (int scan = 0; scan < 100; ++scan) {
    for (const auto& d : SimulateRadarScan(Front(), Rigid2d(), Eigen::Vector2d::Zero(), view, &random).detections) {
      const double x = d.range_m * std::cos(d.azimuth_rad);
      if (std::abs(x - 8.0) < 1.0) ++curb;
      if (std::abs(x - 25.0) < 1.0) ++building;
      if (std::abs(d.range_m - 39.85) < 0.5 && std::abs(d.azimuth_rad) < 0.02) ++hidden;
    }
  }
  EXPECT_GT(curb, 20);
  EXPECT_GT(building, 5 * curb);  // -3 dBsm against 12 dBsm
  EXPECT_LE(hidden, 2);           // clutter at most
}

TEST(RadarModelTest, VegetationReturnsWeakStaticClutterFromInsideTheBush) {
  World world;
  world.vegetation.push_back({{20.0, 0.0}, 2.0, -8.0, 1.0});
  RadarView view;
  view.world = &world;
  Random random(9);
  int inside = 0, static_rate = 0;
  const Eigen::Vector2d v(8.0, 0.0);
  for (int scan = 0; scan < 200; ++scan) {
    for (const auto& d : SimulateRadarScan(Front(), Rigid2d(), v, view, &random).detections) {
      const Eigen::Vector2d p = d.range_m * Eigen::Vector2d(std::cos(d.azimuth_rad), std::sin(d.azimuth_rad));
      if ((p - Eigen::Vector2d(20.0, 0.0)).norm() > 2.6) continue;
      ++inside;
      // Clutter may fall inside the bush now and then; the bush's own returns are static and weak.
      if (std::abs(*d.range_rate_mps + 8.0 * std::cos(d.azimuth_rad)) < 0.6 && d.rcs_dbsm < 2.0) ++static_rate;
    }
  }
  EXPECT_GT(inside, 100);  // about 0.83 per scan
  EXPECT_LT(inside, 260);
  EXPECT_GT(static_rate, 0.97 * inside);
}

}  // namespace
}  // namespace fleetslam::sim
