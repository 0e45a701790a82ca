#include "core/engine/trajectory_builder.h"

#include <gtest/gtest.h>

#include <random>

#include "core/common/time.h"
#include "core/geo/local_enu.h"
#include "core/radar/testing/simulated_radar.h"
#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

SensorMessage At(double t_s, SensorPayload payload) {
  static uint64_t seq = 0;
  return SensorMessage{++seq, SecondsToNanos(t_s), std::move(payload)};
}

VehicleDescription NuScenesLikeVehicle() {
  VehicleDescription v;
  v.vehicle_id = "car-5";
  v.rig = testing::NuScenesLikeRig();
  return v;
}

TrajectoryBuilder Make(const VehicleDescription& v, const TrajectoryBuilderOptions& options = {}) {
  auto b = TrajectoryBuilder::Create(v, options);
  EXPECT_TRUE(b.ok()) << b.status().ToString();
  return std::move(*b);
}

// The vehicle drives straight along x at `speed_mps` from the origin; static points are fixed in the world,
// one car crosses in front of it. Every radar of the rig scans at each cycle time (offset per radar).
struct Drive {
  std::vector<Eigen::Vector2d> static_world_m;
  Eigen::Vector2d car_world_m{30.0, -6.0};
  Eigen::Vector2d car_velocity_world_mps{0.0, 8.0};
  double speed_mps = 8.0;

  std::vector<SensorMessage> Cycle(const SensorRig& rig, double t_s, std::mt19937* rng) const {
    std::vector<SensorMessage> out;
    EgoVelocity ego;
    ego.velocity_vehicle_mps = Eigen::Vector2d(speed_mps, 0.0);
    out.push_back(At(t_s, WheelSpeed{speed_mps}));
    for (size_t i = 0; i < rig.radars.size(); ++i) {
      const double t = t_s + 0.01 * static_cast<double>(i);
      const Eigen::Vector2d ego_world(speed_mps * t, 0.0);
      std::vector<testing::SimTarget> targets;
      for (const auto& p : static_world_m) targets.push_back({p - ego_world});
      const Eigen::Vector2d car = car_world_m + car_velocity_world_mps * t;
      for (double s : {-1.5, -0.5, 0.5, 1.5}) {
        targets.push_back({car + Eigen::Vector2d(0.3 * s, s) - ego_world, car_velocity_world_mps});
      }
      SensorRig one;
      one.radars = {rig.radars[i]};
      out.push_back(At(t, testing::Observe(one, ego, targets, 0.05, rng).front()));
    }
    return out;
  }
};

Drive MakeDrive(std::mt19937* rng) {
  Drive d;
  for (const auto& t : testing::RandomStaticPoints(300, rng)) d.static_world_m.push_back(t.position_vehicle_m);
  return d;
}

TEST(TrajectoryBuilderTest, MapsOnlyStaticDetectionsAtTheFusedPoseAndTracksTheMovingCar) {
  std::mt19937 rng(3);
  const VehicleDescription vehicle = NuScenesLikeVehicle();
  TrajectoryBuilder builder = Make(vehicle);
  const Drive drive = MakeDrive(&rng);
  std::vector<Ray> rays;
  for (int k = 0; k < 20; ++k) {
    for (const auto& m : drive.Cycle(vehicle.rig, 1.0 + 0.1 * k, &rng)) {
      for (const Ray& r : builder.AddMessage(m)) rays.push_back(r);
    }
  }
  for (const Ray& r : builder.Flush()) rays.push_back(r);
  const auto& c = builder.counters();
  EXPECT_EQ(c.cycles, 20u);
  EXPECT_EQ(c.scans, 100u);
  EXPECT_EQ(c.cycles_with_ego_velocity, 20u);
  EXPECT_GT(c.detections_dynamic, 0u);
  EXPECT_EQ(c.detections_inserted, rays.size());
  EXPECT_EQ(c.detections_inserted, c.detections_static + c.detections_unclassified);
  ASSERT_EQ(builder.trajectory().size(), 20u);
  // Wheel speed and Doppler agree on 8 m/s along x: the last node (cycle time ~2.92 s) is ~15 m from the first.
  const Rigid2d last = builder.trajectory().back().T_world_vehicle;
  const double t_last_s = NanosToSeconds(builder.trajectory().back().stamp_ns - builder.trajectory().front().stamp_ns);
  EXPECT_NEAR(last.x_m() - builder.trajectory().front().T_world_vehicle.x_m(), 8.0 * t_last_s, 0.3);
  EXPECT_NEAR(last.y_m(), 0.0, 0.2);
  EXPECT_NEAR(builder.distance_travelled_m(), 8.0 * t_last_s, 0.3);
  // Every mapped hit lies near a static point, in the frame where the first EKF pose is the origin (t = 1 s).
  int far_from_static = 0;
  for (const Ray& r : rays) {
    double best = 1e9;
    for (const auto& p : drive.static_world_m) best = std::min(best, (p - Eigen::Vector2d(8.0, 0.0) - r.hit_m).norm());
    if (best > 1.0) ++far_from_static;
  }
  EXPECT_LE(far_from_static, static_cast<int>(rays.size() / 100)) << "moving detections must not be mapped";
  // The car: one tracked object moving at ~8 m/s across.
  const std::vector<WorldObject> objects = builder.objects();  // a copy: `car` must not refer into a temporary
  ASSERT_FALSE(objects.empty());
  const WorldObject& car = objects.front();
  EXPECT_GT(car.velocity_world_mps.y(), 5.0);
  EXPECT_GT(car.num_detections, 1);
  // Its covariance (x, y, v_x, v_y) in world axes: symmetric, positive, the velocity below the tracker's prior.
  const Eigen::Matrix4d& P = car.covariance_world;
  EXPECT_TRUE(P.isApprox(P.transpose(), 1e-9));
  EXPECT_GT(P.diagonal().minCoeff(), 0.0);
  EXPECT_LT(P(2, 2), 100.0);  // the tracker's prior: 10 m/s
  // The vehicle's own motion at its latest pose: the EKF's 8 m/s straight ahead.
  const VehicleMotion motion = builder.CurrentMotion();
  EXPECT_NEAR(motion.velocity_vehicle_mps.x(), 8.0, 0.2);
  EXPECT_NEAR(motion.velocity_vehicle_mps.y(), 0.0, 0.2);
  EXPECT_GT(motion.velocity_covariance(0, 0), 0.0);
  EXPECT_LT(motion.velocity_covariance(0, 0), 1.0);
}

// With the map's geodetic origin, GNSS fixes place the odometry frame in the world: rays are held back until
// the alignment is known, then released at their world positions.
TEST(TrajectoryBuilderTest, GnssFixesPlaceTheTrajectoryAndItsMapInTheWorldFrame) {
  std::mt19937 rng(5);
  const VehicleDescription vehicle = NuScenesLikeVehicle();
  const GeodeticPoint origin{57.7, 11.97, 0.0};
  const auto enu = LocalEnuConverter::Create(origin);
  ASSERT_TRUE(enu.ok());
  auto created = TrajectoryBuilder::Create(vehicle, TrajectoryBuilderOptions{}, origin);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  TrajectoryBuilder builder = std::move(*created);
  Drive drive = MakeDrive(&rng);
  drive.speed_mps = 20.0;
  // The odometry frame starts at the first message (t = 1 s, world-x 20 m along the drive); the drive's own
  // frame sits at (500, 300) in the world, rotated by 60 degrees.
  const Rigid2d T_world_drive({500.0, 300.0}, kPi / 3);
  const Rigid2d T_world_odom = T_world_drive * Rigid2d({20.0, 0.0}, 0.0);
  std::vector<Ray> rays;
  size_t rays_before_alignment = 0;
  for (int k = 0; k < 70; ++k) {
    const double t = 1.0 + 0.1 * k;
    for (const auto& m : drive.Cycle(vehicle.rig, t, &rng)) {
      for (const Ray& r : builder.AddMessage(m)) rays.push_back(r);
    }
    if (k % 5 == 0) {
      const Eigen::Vector2d antenna_world = T_world_drive * Eigen::Vector2d(drive.speed_mps * t, 0.0);
      const GeodeticPoint p = enu->FromEnu(Eigen::Vector3d(antenna_world.x(), antenna_world.y(), 0.0));
      for (const Ray& r : builder.AddMessage(At(t, GnssFix{p.latitude_deg, p.longitude_deg, 0.0, 0.5, 1.0, GnssFixType::kSingle}))) {
        rays.push_back(r);
      }
    }
    if (builder.alignment().state() == AlignmentState::kWaiting) rays_before_alignment = rays.size();
  }
  EXPECT_EQ(rays_before_alignment, 0u);
  ASSERT_EQ(builder.alignment().state(), AlignmentState::kAligned);
  EXPECT_GT(builder.counters().detections_held_back, 0u);
  EXPECT_EQ(builder.counters().detections_inserted, rays.size());
  EXPECT_NEAR(NormalizeAngle(builder.alignment().T_world_odom().yaw_rad() - T_world_odom.yaw_rad()), 0.0, 0.01);
  EXPECT_NEAR((builder.alignment().T_world_odom().translation() - T_world_odom.translation()).norm(), 0.0, 0.5);
  EXPECT_NEAR((builder.CurrentPose().T_world_vehicle.translation() -
               T_world_drive * Eigen::Vector2d(drive.speed_mps * 7.9, 0.0)).norm(), 0.0, 1.0);
  int far = 0;
  for (const Ray& r : rays) {
    double best = 1e9;
    for (const auto& p : drive.static_world_m) best = std::min(best, (T_world_drive * p - r.hit_m).norm());
    if (best > 1.5) ++far;
  }
  EXPECT_LE(far, static_cast<int>(rays.size() / 50));
}

TEST(TrajectoryBuilderTest, ScansOfDifferentRadarsWithinTheSpanFormOneCycle) {
  VehicleDescription vehicle = NuScenesLikeVehicle();
  TrajectoryBuilder builder = Make(vehicle);
  RadarDetection d;
  d.range_m = 20.0;
  EXPECT_TRUE(builder.AddMessage(At(1.00, RadarScan{"front", {d}})).empty());
  EXPECT_TRUE(builder.AddMessage(At(1.03, RadarScan{"front_left", {d}})).empty());
  EXPECT_EQ(builder.counters().cycles, 0u);
  // The same radar again closes the cycle of two scans.
  builder.AddMessage(At(1.07, RadarScan{"front", {d}}));
  EXPECT_EQ(builder.counters().cycles, 1u);
  // Beyond the span (0.08 s after the open cycle's first scan) closes it as well.
  builder.AddMessage(At(1.20, RadarScan{"front_left", {d}}));
  EXPECT_EQ(builder.counters().cycles, 2u);
  builder.Flush();
  EXPECT_EQ(builder.counters().cycles, 3u);
  EXPECT_EQ(builder.trajectory().size(), 3u);
  EXPECT_TRUE(builder.Flush().empty());
}

// A radar pause longer than the EKF's history (intel has a 10 s gap between two laser scans): the open cycle
// is processed by the odometry half a history later, at its own time's pose, not at the pose 10 s on.
TEST(TrajectoryBuilderTest, ACycleBeforeARadarPauseIsPlacedAtItsOwnTime) {
  TrajectoryBuilderOptions options;
  options.local_slam.enabled = false;
  TrajectoryBuilder builder = Make(testing::TestVehicle(), options);
  RadarDetection d;
  d.range_m = 20.0;
  for (int k = 0; k <= 10; ++k) builder.AddMessage(At(1.0 + 0.1 * k, WheelSpeed{2.0}));
  builder.AddMessage(At(2.0, RadarScan{"front", {d}}));
  for (int k = 1; k <= 120; ++k) builder.AddMessage(At(2.0 + 0.1 * k, WheelSpeed{2.0}));  // 12 s, no scan
  builder.AddMessage(At(14.0, RadarScan{"front", {d}}));
  builder.Flush();
  const auto trajectory = builder.trajectory();
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[0].stamp_ns, SecondsToNanos(2.0));
  // 2 m/s from t = 1 s: x = 2 m at t = 2 s (it was 24 m, the pose when the next scan closed the cycle).
  EXPECT_NEAR(trajectory[0].T_world_vehicle.x_m(), 2.0, 0.1);
  EXPECT_NEAR(trajectory[1].T_world_vehicle.x_m(), 26.0, 0.1);
}

TEST(TrajectoryBuilderTest, GenericRangeSensorDetectionsAreMappedOnlyWhenUnclassifiedAreInserted) {
  VehicleDescription vehicle = testing::TestVehicle();
  vehicle.rig.radars[0].model = RadarModel::kGenericRange;
  RadarDetection d;
  d.range_m = 20.0;
  d.azimuth_rad = 0.0;
  for (bool insert : {true, false}) {
    TrajectoryBuilderOptions options;
    options.insert_unclassified = insert;
    TrajectoryBuilder builder = Make(vehicle, options);
    builder.AddMessage(At(1.0, WheelSpeed{0.0}));
    builder.AddMessage(At(2.0, RadarScan{"front", {d}}));
    const auto rays = builder.Flush();
    EXPECT_EQ(builder.counters().detections_unclassified, 1u);
    ASSERT_EQ(rays.size(), insert ? 1u : 0u);
    if (insert) {
      // Standing at the origin; radar mounted 3.6 m ahead; detection 20 m further.
      EXPECT_NEAR(rays[0].origin_m.x(), 3.6, 1e-6);
      EXPECT_NEAR(rays[0].hit_m.x(), 23.6, 1e-6);
      EXPECT_NEAR(rays[0].range_sigma_m, 0.3, 1e-12);  // the mount's default
    }
  }
}

TEST(TrajectoryBuilderTest, YawRateTurnsTheVehicle) {
  TrajectoryBuilder builder = Make(testing::TestVehicle());
  Imu imu;
  imu.angular_velocity_radps.z() = kPi / 4;
  for (int k = 0; k <= 100; ++k) builder.AddMessage(At(1.0 + 0.01 * k, imu));
  builder.AddMessage(At(2.0, WheelSpeed{0.0}));
  builder.AddMessage(At(2.0, GnssFix{}));
  EXPECT_NEAR(builder.CurrentPose().T_world_vehicle.yaw_rad(), kPi / 4, 0.05);
  EXPECT_EQ(builder.counters().gnss_fixes, 1u);
  EXPECT_EQ(builder.counters().imus, 101u);
}

TEST(TrajectoryBuilderTest, InvalidOptionsNameTheField) {
  TrajectoryBuilderOptions options;
  options.max_cycle_span_s = 0.0;
  const auto b = TrajectoryBuilder::Create(testing::TestVehicle(), options);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(b.status().message().find("max_cycle_span_s"), std::string::npos) << b.status().ToString();
}

}  // namespace
}  // namespace fleetslam

namespace fleetslam {
namespace {

TEST(TrajectoryBuilderTest, RadarSpreadIsTheExtentOfTheMountsAlongTheCar) {
  SensorRig rig;
  EXPECT_EQ(RadarLongitudinalSpreadM(rig), 0.0);
  for (const double x_m : {3.663, 3.86, -0.562}) {
    RadarMount m;
    m.T_vehicle_sensor.translation() = Eigen::Vector3d(x_m, 0.5, 0.5);
    rig.radars.push_back(m);
  }
  EXPECT_NEAR(RadarLongitudinalSpreadM(rig), 3.86 + 0.562, 1e-12);
  TrajectoryBuilderOptions options;
  options.doppler_yaw_rate_min_radar_spread_m = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("doppler_yaw_rate_min_radar_spread_m"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
