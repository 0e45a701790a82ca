#include "core/dataset/carmen_odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"

namespace fleetslam {
namespace {

CarmenScan Pose(double stamp_s, double x, double y, double theta) {
  CarmenScan s;
  s.stamp_s = stamp_s;
  s.x_m = x;
  s.y_m = y;
  s.theta_rad = theta;
  return s;
}

// Forward, a turn with lateral motion, backing up, turning in place (with a stamp that goes backwards), forward.
std::vector<CarmenScan> Drive() {
  return {Pose(10.0, 0, 0, 0.1), Pose(13.0, 1.0, 0.2, 0.3), Pose(16.0, 1.5, 1.0, 1.4),
          Pose(18.0, 1.0, 0.8, 1.3), Pose(17.9, 1.0, 0.8, -2.5), Pose(26.0, 0.5, 0.0, -2.0),
          Pose(29.0, 0.2, -0.5, -2.1), Pose(32.0, -0.1, -1.0, -2.0), Pose(35.0, -0.4, -1.5, -2.0),
          Pose(38.0, -0.7, -2.0, -1.9), Pose(41.0, -1.0, -2.5, -2.0)};
}

// Zero-order-hold integration of the samples, as the EKF sees them.
struct Integrated {
  double x, y, theta;
};
std::vector<Integrated> IntegrateAtScans(const CarmenOdometry& o, const std::vector<int64_t>& stamps,
                                         const CarmenScan& start) {
  std::vector<Integrated> out;
  double x = start.x_m, y = start.y_m, th = start.theta_rad;
  size_t scan = 0;
  for (size_t k = 0; k < o.samples.size(); ++k) {
    while (scan < stamps.size() && stamps[scan] <= o.samples[k].stamp_ns) {
      out.push_back({x, y, th});
      ++scan;
    }
    if (k + 1 == o.samples.size()) break;
    const double dt = 1e-9 * static_cast<double>(o.samples[k + 1].stamp_ns - o.samples[k].stamp_ns);
    const double v = o.samples[k].wheel_speed.speed_mps, w = o.samples[k].imu.angular_velocity_radps.z();
    if (std::abs(w) < 1e-12) {
      x += v * dt * std::cos(th);
      y += v * dt * std::sin(th);
    }
    th += w * dt;
  }
  return out;
}

TEST(CarmenOdometryTest, RaisesStampsThatGoBackwards) {
  StatusOr<CarmenTiming> t = CarmenScanTimes(Drive());
  ASSERT_TRUE(t.ok());
  EXPECT_FALSE(t->rebuilt);
  EXPECT_EQ(t->raised_stamps, 1);
  for (size_t i = 1; i < t->scan_stamps_ns.size(); ++i) EXPECT_GT(t->scan_stamps_ns[i], t->scan_stamps_ns[i - 1]);
  EXPECT_EQ(t->scan_stamps_ns[0], 10'000'000'000);
  EXPECT_EQ(t->scan_stamps_ns[3], 18'000'000'000);
}

TEST(CarmenOdometryTest, RebuildsCoarseStamps) {
  std::vector<CarmenScan> scans = Drive();
  for (CarmenScan& s : scans) s.stamp_s = 1.13486e9;
  StatusOr<CarmenTiming> t = CarmenScanTimes(scans);
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->rebuilt);
  // 1.02 m forward at 0.5 m/s in the middle half: 4.08 s.
  EXPECT_NEAR(1e-9 * static_cast<double>(t->scan_stamps_ns[1] - t->scan_stamps_ns[0]), 2.0 * std::hypot(1.0, 0.2) / 0.5, 1e-6);
  scans[2].stamp_s = -1.0;
  EXPECT_FALSE(CarmenScanTimes(scans).ok());
}

TEST(CarmenOdometryTest, NoiseFreeOdometryReproducesTheReference) {
  const std::vector<CarmenScan> scans = Drive();
  const CarmenTiming t = *CarmenScanTimes(scans);
  const CarmenOdometry o = MakeCarmenOdometry(scans, t.scan_stamps_ns, CarmenOdometryOptions{});
  EXPECT_EQ(o.scale_error, 0.0);
  const std::vector<Integrated> at = IntegrateAtScans(o, t.scan_stamps_ns, scans[0]);
  ASSERT_EQ(at.size(), scans.size());
  for (size_t i = 0; i < scans.size(); ++i) {
    EXPECT_NEAR(at[i].x, scans[i].x_m, 1e-6) << i;
    EXPECT_NEAR(at[i].y, scans[i].y_m, 1e-6) << i;
    EXPECT_NEAR(NormalizeAngle(at[i].theta - scans[i].theta_rad), 0.0, 1e-6) << i;
  }
  for (const CarmenOdometrySample& s : o.samples) {
    // Specific force of planar motion: a_y = v w (zero here: the robot drives straight or turns in place).
    EXPECT_DOUBLE_EQ(s.imu.linear_acceleration_mps2.y(),
                     s.wheel_speed.speed_mps * s.imu.angular_velocity_radps.z());
    EXPECT_DOUBLE_EQ(s.imu.linear_acceleration_mps2.z(), 9.81);
    EXPECT_LE(std::abs(s.imu.angular_velocity_radps.z()), 6.0 + 1e-9);
    EXPECT_LE(std::abs(s.wheel_speed.speed_mps), 3.0 + 1e-9);
  }
  EXPECT_EQ(o.samples.back().stamp_ns, t.scan_stamps_ns.back());
  EXPECT_EQ(o.samples[2].wheel_speed.speed_mps, 0.0);  // rotating first
}

TEST(CarmenOdometryTest, SeededDriftIsDeterministicAndInRange) {
  const std::vector<CarmenScan> scans = Drive();
  const CarmenTiming t = *CarmenScanTimes(scans);
  CarmenOdometryOptions options;
  options.seed = 7;
  const CarmenOdometry a = MakeCarmenOdometry(scans, t.scan_stamps_ns, options);
  const CarmenOdometry b = MakeCarmenOdometry(scans, t.scan_stamps_ns, options);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].wheel_speed.speed_mps, b.samples[k].wheel_speed.speed_mps);
    EXPECT_EQ(a.samples[k].imu.angular_velocity_radps, b.samples[k].imu.angular_velocity_radps);
  }
  EXPECT_GE(std::abs(a.scale_error), 0.01);
  EXPECT_LE(std::abs(a.scale_error), 0.02);
  EXPECT_GE(std::abs(a.gyro_bias_radps), 0.2 * kPi / 180.0);
  EXPECT_LE(std::abs(a.gyro_bias_radps), 0.5 * kPi / 180.0);
  options.seed = 8;
  const CarmenOdometry c = MakeCarmenOdometry(scans, t.scan_stamps_ns, options);
  EXPECT_NE(a.gyro_bias_radps, c.gyro_bias_radps);
}

}  // namespace
}  // namespace fleetslam
