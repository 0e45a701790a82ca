#include "core/radar/doppler.h"

#include <gtest/gtest.h>

#include <random>

#include "core/common/math.h"
#include "core/radar/testing/simulated_radar.h"

namespace fleetslam {
namespace {

EgoVelocity Ego(double vx, double vy, double w) {
  EgoVelocity e;
  e.velocity_vehicle_mps = Eigen::Vector2d(vx, vy);
  e.yaw_rate_radps = w;
  return e;
}

TEST(DopplerTest, StaticRangeRateOfSeed003) {
  // A radar on the left side looking left, vehicle turning: v_s = v_O + w x r (eq. 3.13).
  const RadarMount m = testing::MakeMount("left", 2.0, 1.0, kPi / 2);
  RadarDetection d;
  d.azimuth_rad = 0.0;  // boresight: vehicle +y
  d.range_rate_mps = 0.0;
  const DopplerObservation o = MakeDopplerObservation(d, m, 0.1);
  EXPECT_NEAR(o.direction_vehicle.y(), 1.0, 1e-12);
  EXPECT_NEAR(o.stddev_mps, 0.1, 1e-12);  // the mount's range_rate_rms_mps
  const EgoVelocity e = Ego(10.0, 0.5, 0.2);
  const Eigen::Vector2d v_s = PointVelocityVehicle(e, o.sensor_position_vehicle_m);
  EXPECT_NEAR(v_s.x(), 10.0 - 0.2 * 1.0, 1e-12);
  EXPECT_NEAR(v_s.y(), 0.5 + 0.2 * 2.0, 1e-12);
  EXPECT_NEAR(PredictedStaticRangeRate(o, e), -(0.5 + 0.4), 1e-12);  // eq. 4.14
}

TEST(DopplerTest, OdometryThresholdClassifierOfSeed000) {
  const RadarMount m = testing::MakeMount("front", 3.4, 0.0, 0.0);
  const EgoVelocity odo = Ego(10.0, 0.0, 0.0);
  std::mt19937 rng(1);
  RadarDetection still, mover;
  ASSERT_TRUE(testing::Detect(m, odo, {Eigen::Vector2d(30.0, 0.0)}, 0.0, &rng, &still));
  ASSERT_TRUE(testing::Detect(m, odo, {Eigen::Vector2d(30.0, 2.0), Eigen::Vector2d(-5.0, 0.0)}, 0.0, &rng, &mover));
  const auto dynamic = ClassifyDynamicByOdometry({MakeDopplerObservation(still, m, 0.1), MakeDopplerObservation(mover, m, 0.1)},
                                                 odo, 0.5);
  EXPECT_EQ(dynamic, (std::vector<uint8_t>{0, 1}));
}

TEST(DopplerTest, MotionOverIsTheExactArc) {
  const EgoVelocity e = Ego(5.0, 0.0, 0.5);
  const double period = 2.0 * kPi / 0.5;
  EXPECT_NEAR(MotionOver(e, period).translation().norm(), 0.0, 1e-9);
  const Rigid2d quarter = MotionOver(e, period / 4);
  EXPECT_NEAR(quarter.x_m(), 10.0, 1e-9);
  EXPECT_NEAR(quarter.y_m(), 10.0, 1e-9);
  // Going back undoes going forward.
  const Rigid2d round_trip = MotionOver(Ego(3.0, 1.0, -0.3), 0.7) * MotionOver(Ego(3.0, 1.0, -0.3), -0.7);
  EXPECT_NEAR(round_trip.translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR(MotionOver(Ego(2.0, 0.0, 0.0), 1.5).x_m(), 3.0, 1e-12);
}

}  // namespace
}  // namespace fleetslam
