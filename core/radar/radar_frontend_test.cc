#include "core/radar/radar_frontend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/common/testing/invalid_options.h"
#include "core/common/time.h"
#include "core/radar/testing/simulated_radar.h"

namespace fleetslam {
namespace {

TEST(RadarFrontendTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<RadarFrontendOptions>({
      FLEETSLAM_SPOIL(filter.max_ego_speed_mps, 0.0),
      FLEETSLAM_SPOIL(ego_velocity.confidence, 1.0),
      FLEETSLAM_SPOIL(dbscan.epsilon_m, 0.0),
      FLEETSLAM_SPOIL(tracker.gate_chi2, 0.0),
      FLEETSLAM_SPOIL(default_range_rate_stddev_mps, 0.0),
      FLEETSLAM_SPOIL(odometry_dynamic_threshold_mps, -0.5),
      FLEETSLAM_SPOIL(max_prior_velocity_error_mps, 0.0),
      FLEETSLAM_SPOIL(max_prior_yaw_rate_error_radps, -0.15),
      FLEETSLAM_SPOIL(track_min_speed_mps, -1.0),
      FLEETSLAM_SPOIL(track_margin_along_m, -1.0),
      FLEETSLAM_SPOIL(track_margin_across_m, std::nan("")),
  });
}

// A world of static points and one car (five reflections), seen by the rig driving with `ego` from the origin.
struct World {
  std::vector<Eigen::Vector2d> static_world_m;
  Eigen::Vector2d car_start_world_m{25.0, 4.0};
  Eigen::Vector2d car_velocity_world_mps{-9.0, 0.0};
  std::vector<double> car_reflections_m = {-2.0, -1.0, 0.0, 1.0, 2.0};  // along the car
  EgoVelocity ego;

  // Scans of all radars; radar i observes at t_s + offsets_s[i].
  std::vector<RadarScan> Observe(const SensorRig& rig, double t_s, const std::vector<double>& offsets_s,
                                 std::mt19937* rng) const {
    std::vector<RadarScan> scans;
    for (size_t i = 0; i < rig.radars.size(); ++i) {
      const double t = t_s + offsets_s[i];
      const Rigid2d T_vehicle_world = MotionOver(ego, t).inverse();
      std::vector<testing::SimTarget> targets;
      for (const Eigen::Vector2d& p : static_world_m) targets.push_back({T_vehicle_world * p});
      const Eigen::Vector2d car = car_start_world_m + car_velocity_world_mps * t;
      for (double s : car_reflections_m) {
        targets.push_back({T_vehicle_world * (car + Eigen::Vector2d(s, 0.2 * s)),
                           T_vehicle_world.rotation() * car_velocity_world_mps});
      }
      SensorRig one;
      one.radars = {rig.radars[i]};
      scans.push_back(testing::Observe(one, ego, targets, 0.08, rng).front());
    }
    return scans;
  }
};

World MakeWorld(std::mt19937* rng) {
  World w;
  w.static_world_m.clear();
  for (const testing::SimTarget& t : testing::RandomStaticPoints(300, rng)) w.static_world_m.push_back(t.position_vehicle_m);
  w.ego.velocity_vehicle_mps = Eigen::Vector2d(7.0, 0.0);
  w.ego.yaw_rate_radps = 0.1;
  return w;
}

std::vector<StampedRadarScan> Stamped(const std::vector<RadarScan>& scans, double t_s, const std::vector<double>& off) {
  std::vector<StampedRadarScan> out;
  for (size_t i = 0; i < scans.size(); ++i) out.push_back({SecondsToNanos(1.0 + t_s + off[i]), &scans[i]});
  return out;
}

TEST(RadarFrontendTest, OneCycleGivesEgoVelocityStaticPointsAndTheMovingCar) {
  std::mt19937 rng(1);
  const SensorRig rig = testing::NuScenesLikeRig();
  const World world = MakeWorld(&rng);
  const std::vector<double> offsets = {0.0, 0.0, 0.0, 0.0, 0.0};
  auto frontend = RadarFrontend::Create(rig, RadarFrontendOptions{});
  ASSERT_TRUE(frontend.ok());
  const auto scans = world.Observe(rig, 0.0, offsets, &rng);
  const auto result = frontend->ProcessCycle(Stamped(scans, 0.0, offsets));
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_TRUE(result->ego_velocity.has_value()) << result->ego_velocity_status.ToString();
  EXPECT_EQ(result->ego_velocity->model, EgoMotionModel::kFull);
  EXPECT_NEAR(result->ego_velocity->velocity.velocity_vehicle_mps.x(), 7.0, 0.05);
  EXPECT_NEAR(result->ego_velocity->velocity.yaw_rate_radps, 0.1, 0.01);
  EXPECT_EQ(result->stamp_ns, SecondsToNanos(1.0));
  ASSERT_EQ(result->objects.size(), 1u);
  EXPECT_NEAR(result->objects[0].position_vehicle_m.x(), 25.0, 1.0);
  EXPECT_NEAR(result->objects[0].position_vehicle_m.y(), 4.0, 1.0);
  EXPECT_LT(result->objects[0].velocity_vehicle_mps.x(), -6.0);  // radial part observed at once
  EXPECT_GT(result->static_detections.size(), 100u);
  // Static points map to where they are: compare with the nearest simulated point.
  for (const FrontendDetection& d : result->static_detections) {
    double best = 1e9;
    for (const Eigen::Vector2d& p : world.static_world_m) best = std::min(best, (p - d.point_vehicle_m).norm());
    ASSERT_LT(best, 1e-6);
  }
  EXPECT_EQ(result->filter_counts.input, result->filter_counts.kept());
}

TEST(RadarFrontendTest, LoneMoverIsIsolatedAndOdometryUsesTheSeed000Threshold) {
  std::mt19937 rng(6);
  const SensorRig rig = testing::NuScenesLikeRig();
  World world = MakeWorld(&rng);
  world.car_start_world_m = Eigen::Vector2d(200.0, 200.0);  // out of sight
  const std::vector<double> offsets(5, 0.0);
  auto scans = world.Observe(rig, 0.0, offsets, &rng);
  RadarDetection lone;  // a single reflection of a pedestrian walking away at 1.5 m/s, 12 m ahead of the front radar
  ASSERT_TRUE(testing::Detect(rig.radars[0], world.ego, {Eigen::Vector2d(15.4, 0.0), Eigen::Vector2d(1.5, 0.0)}, 0.0,
                              &rng, &lone));
  scans[0].detections.push_back(lone);
  auto frontend = RadarFrontend::Create(rig, RadarFrontendOptions{});
  ASSERT_TRUE(frontend.ok());
  const auto result = frontend->ProcessCycle(Stamped(scans, 0.0, offsets));
  ASSERT_TRUE(result.ok() && result->ego_velocity);
  EXPECT_EQ(result->labels[0].back(), DetectionLabel::kDynamicIsolated);
  EXPECT_TRUE(result->objects.empty());
  ASSERT_EQ(result->dynamic_detections.size(), 1u);
  EXPECT_EQ(result->dynamic_detections[0].object_index, -1);
  EXPECT_NEAR(result->dynamic_detections[0].radial_speed_mps, 1.5, 0.1);
  // With odometry, the seed 000 eq. 1 threshold (0.5 m/s by default) decides: 1.5 m/s is dynamic, and an
  // odometry speed 0.3 m/s too low makes every static detection ahead look like it moves.
  EgoVelocity odometry = world.ego;
  auto with_odometry = RadarFrontend::Create(rig, RadarFrontendOptions{});
  const auto same = with_odometry->ProcessCycle(Stamped(scans, 0.0, offsets), odometry);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->labels[0].back(), DetectionLabel::kDynamicIsolated);
  odometry.velocity_vehicle_mps.x() -= 1.0;
  auto wrong = RadarFrontend::Create(rig, RadarFrontendOptions{});
  const auto biased = wrong->ProcessCycle(Stamped(scans, 0.0, offsets), odometry);
  ASSERT_TRUE(biased.ok());
  EXPECT_GT(biased->dynamic_detections.size(), result->static_detections.size() / 3);
}

TEST(RadarFrontendTest, AsynchronousRadarsAreCompensatedToTheCycleTime) {
  std::mt19937 rng(2);
  const SensorRig rig = testing::NuScenesLikeRig();
  const World world = MakeWorld(&rng);
  const std::vector<double> offsets = {-0.03, -0.01, 0.0, 0.02, 0.035};
  auto frontend = RadarFrontend::Create(rig, RadarFrontendOptions{});
  ASSERT_TRUE(frontend.ok());
  const auto scans = world.Observe(rig, 0.0, offsets, &rng);
  const auto result = frontend->ProcessCycle(Stamped(scans, 0.0, offsets));
  ASSERT_TRUE(result.ok() && result->ego_velocity);
  // Every static point, moved to the cycle time, lies where the world point is seen from the pose then.
  const Rigid2d T_vehicle_world = MotionOver(world.ego, NanosToSeconds(result->stamp_ns) - 1.0).inverse();
  for (const FrontendDetection& d : result->static_detections) {
    double best = 1e9;
    for (const Eigen::Vector2d& p : world.static_world_m) best = std::min(best, (T_vehicle_world * p - d.point_vehicle_m).norm());
    ASSERT_LT(best, 0.02) << "scan " << d.scan_index;
  }
}

TEST(RadarFrontendTest, ObjectIdIsStableOverCycles) {
  std::mt19937 rng(3);
  const SensorRig rig = testing::NuScenesLikeRig();
  const World world = MakeWorld(&rng);
  const std::vector<double> offsets = {0.0, 0.01, -0.01, 0.02, -0.02};
  auto frontend = RadarFrontend::Create(rig, RadarFrontendOptions{});
  ASSERT_TRUE(frontend.ok());
  uint64_t id = 0;
  for (int k = 0; k < 6; ++k) {
    const double t = 0.1 * k;
    const auto scans = world.Observe(rig, t, offsets, &rng);
    const auto result = frontend->ProcessCycle(Stamped(scans, t, offsets));
    ASSERT_TRUE(result.ok());
    ASSERT_EQ(result->objects.size(), 1u) << "cycle " << k;
    if (k == 0) id = result->objects[0].id;
    EXPECT_EQ(result->objects[0].id, id);
  }
}

TEST(RadarFrontendTest, SingleRadarFallsBackToNoSideSlip) {
  std::mt19937 rng(4);
  SensorRig rig;
  rig.radars = {testing::MakeMount("front", 3.4, 0.0, 0.0)};
  World world = MakeWorld(&rng);
  auto frontend = RadarFrontend::Create(rig, RadarFrontendOptions{});
  ASSERT_TRUE(frontend.ok());
  const auto scans = world.Observe(rig, 0.0, {0.0}, &rng);
  const auto result = frontend->ProcessCycle(Stamped(scans, 0.0, {0.0}));
  ASSERT_TRUE(result.ok() && result->ego_velocity) << result->ego_velocity_status.ToString();
  EXPECT_EQ(result->ego_velocity->model, EgoMotionModel::kNoSideSlip);
  EXPECT_NEAR(result->ego_velocity->velocity.velocity_vehicle_mps.x(), 7.0, 0.1);
}

TEST(RadarFrontendTest, RangeOnlySensorIsUnclassifiedAndUnknownSensorIsAnError) {
  std::mt19937 rng(5);
  SensorRig rig;
  rig.radars = {testing::MakeMount("lidar_like", 0.0, 0.0, 0.0, RadarModel::kGenericRange)};
  const World world = MakeWorld(&rng);
  auto frontend = RadarFrontend::Create(rig, RadarFrontendOptions{});
  ASSERT_TRUE(frontend.ok());
  auto scans = world.Observe(rig, 0.0, {0.0}, &rng);
  for (RadarDetection& d : scans[0].detections) d.range_rate_mps.reset();
  const auto result = frontend->ProcessCycle(Stamped(scans, 0.0, {0.0}));
  ASSERT_TRUE(result.ok());
  EXPECT_FALSE(result->ego_velocity.has_value());
  EXPECT_EQ(result->ego_velocity_status.code(), StatusCode::kFailedPrecondition);
  EXPECT_TRUE(result->static_detections.empty());
  EXPECT_GT(result->unclassified_detections.size(), 10u);
  scans[0].sensor_id = "nope";
  const auto bad = frontend->ProcessCycle(Stamped(scans, 0.0, {0.0}));
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("'nope'"), std::string::npos);
  EXPECT_EQ(frontend->ProcessCycle({}).status().code(), StatusCode::kInvalidArgument);
}

// An oncoming car passing beside the vehicle: its line of sight turns perpendicular to its motion, where its
// range rate is that of a static object. Its track, from the cycles in which it was still seen moving, keeps
// those detections out of the static set.
int StaticNearPassingCar(bool use_tracks) {
  std::mt19937 rng(5);
  const SensorRig rig = testing::NuScenesLikeRig();
  World world = MakeWorld(&rng);
  world.ego.yaw_rate_radps = 0.0;
  world.car_start_world_m = {30.0, 3.5};
  world.car_reflections_m.clear();
  for (double x = -2.0; x <= 2.0; x += 0.1) world.car_reflections_m.push_back(x);  // its whole side
  const std::vector<double> offsets = {0.0, 0.0, 0.0, 0.0, 0.0};
  RadarFrontendOptions options;
  options.static_in_tracks_is_dynamic = use_tracks;
  auto frontend = RadarFrontend::Create(rig, options);
  int near = 0;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;  // the car is beside the vehicle at t = 30 / 16 = 1.9 s
    const auto scans = world.Observe(rig, t, offsets, &rng);
    const auto result = frontend->ProcessCycle(Stamped(scans, t, offsets));
    if (!result.ok() || t < 1.6) continue;
    const Eigen::Vector2d car_vehicle = MotionOver(world.ego, t).inverse() * (world.car_start_world_m + world.car_velocity_world_mps * t);
    // Static detections that are the car's reflections (nearer to one of them than to any static point).
    const Rigid2d T_vehicle_world = MotionOver(world.ego, t).inverse();
    for (const FrontendDetection& d : result->static_detections) {
      double to_car = 1e9, to_static = 1e9;
      for (double x : world.car_reflections_m) to_car = std::min(to_car, (car_vehicle + Eigen::Vector2d(x, 0.2 * x) - d.point_vehicle_m).norm());
      for (const Eigen::Vector2d& p : world.static_world_m) to_static = std::min(to_static, (T_vehicle_world * p - d.point_vehicle_m).norm());
      near += to_car < to_static ? 1 : 0;
    }
  }
  return near;
}

TEST(RadarFrontendTest, ACarPassingBesideIsNotMappedAsStatic) {
  const int without_tracks = StaticNearPassingCar(false);
  EXPECT_GT(without_tracks, 0) << "the scenario must produce static-looking detections of the passing car";
  EXPECT_EQ(StaticNearPassingCar(true), 0) << "without tracks: " << without_tracks;
}


// A Doppler fit far from the odometry's motion (here: a prior of 12 m/s against the true 7) is refused, and
// the cycle is labelled with the prior (seed 000 eq. 1), as when a mover wins the consensus in a sparse scene.
TEST(RadarFrontendTest, ADopplerFitFarFromThePriorIsRefused) {
  std::mt19937 rng(7);
  const SensorRig rig = testing::NuScenesLikeRig();
  const World world = MakeWorld(&rng);
  const std::vector<double> offsets = {0.0, 0.0, 0.0, 0.0, 0.0};
  const auto scans = world.Observe(rig, 0.0, offsets, &rng);
  auto agreeing = RadarFrontend::Create(rig, RadarFrontendOptions{});
  const auto ok = agreeing->ProcessCycle(Stamped(scans, 0.0, offsets), std::nullopt, world.ego);
  ASSERT_TRUE(ok.ok());
  EXPECT_TRUE(ok->ego_velocity.has_value()) << "a fit that agrees with the prior is kept";
  EgoVelocity wrong = world.ego;
  wrong.velocity_vehicle_mps.x() = 12.0;
  auto checked = RadarFrontend::Create(rig, RadarFrontendOptions{});
  const auto refused = checked->ProcessCycle(Stamped(scans, 0.0, offsets), std::nullopt, wrong);
  ASSERT_TRUE(refused.ok());
  EXPECT_FALSE(refused->ego_velocity.has_value());
  EXPECT_NE(refused->ego_velocity_status.ToString().find("disagrees with the odometry"), std::string::npos);
  // Labelled with the (wrong) prior: the static world no longer looks static.
  EXPECT_LT(refused->static_detections.size(), ok->static_detections.size() / 2);
  EXPECT_TRUE(refused->unclassified_detections.empty());
}

// Without a Doppler fit (too few static points for one), a prior labels the cycle instead of
// leaving every detection unclassified.
TEST(RadarFrontendTest, APriorLabelsACycleWithoutADopplerFit) {
  std::mt19937 rng(8);
  const SensorRig rig = testing::NuScenesLikeRig();
  World world = MakeWorld(&rng);
  world.static_world_m.resize(3);  // too few for a fit
  const std::vector<double> offsets = {0.0, 0.0, 0.0, 0.0, 0.0};
  const auto scans = world.Observe(rig, 0.0, offsets, &rng);
  auto plain = RadarFrontend::Create(rig, RadarFrontendOptions{});
  const auto without = plain->ProcessCycle(Stamped(scans, 0.0, offsets));
  ASSERT_TRUE(without.ok());
  ASSERT_FALSE(without->ego_velocity.has_value());
  EXPECT_TRUE(without->static_detections.empty());
  EXPECT_FALSE(without->unclassified_detections.empty());
  auto with_prior = RadarFrontend::Create(rig, RadarFrontendOptions{});
  const auto with = with_prior->ProcessCycle(Stamped(scans, 0.0, offsets), std::nullopt, world.ego);
  ASSERT_TRUE(with.ok());
  EXPECT_TRUE(with->unclassified_detections.empty());
  EXPECT_FALSE(with->static_detections.empty());
  EXPECT_FALSE(with->dynamic_detections.empty());  // the car
}

}  // namespace
}  // namespace fleetslam
