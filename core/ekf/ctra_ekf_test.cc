#include "core/ekf/ctra_ekf.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cstdio>
#include <random>

#include "core/common/math.h"
#include "core/common/testing/invalid_options.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

TEST(CtraEkfTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<CtraEkfOptions>({
      FLEETSLAM_SPOIL(process_noise.jerk_x_mps3, -2.0),
      FLEETSLAM_SPOIL(process_noise.yaw_rate_gain_per_sqrt_s, std::nan("")),
      FLEETSLAM_SPOIL(process_noise.velocity_mps_per_sqrt_s, -0.05),
      FLEETSLAM_SPOIL(wheel_speed_stddev_mps, 0.0),
      FLEETSLAM_SPOIL(zero_lateral_speed_stddev_mps, -0.1),
      FLEETSLAM_SPOIL(imu_accel_stddev_mps2, 0.0),
      FLEETSLAM_SPOIL(imu_gyro_stddev_radps, 0.0),
      FLEETSLAM_SPOIL(gnss_default_stddev_m, 0.0),
      FLEETSLAM_SPOIL(radar_covariance_scale, 0.0),
      FLEETSLAM_SPOIL(gate_chi2[1], 0.0),
      FLEETSLAM_SPOIL(max_consecutive_gated, -1),
      FLEETSLAM_SPOIL(replay_window_s, -1.0),
      FLEETSLAM_SPOIL(history_s, 0.5),  // shorter than the replay window
      FLEETSLAM_SPOIL(max_predict_step_s, 0.0),
      FLEETSLAM_SPOIL(max_extrapolation_s, -0.5),
      FLEETSLAM_SPOIL(initial_position_stddev_m, 0.0),
      FLEETSLAM_SPOIL(initial_heading_stddev_rad, 0.0),
      FLEETSLAM_SPOIL(initial_speed_stddev_mps, 0.0),
      FLEETSLAM_SPOIL(initial_accel_stddev_mps2, 0.0),
      FLEETSLAM_SPOIL(initial_yaw_rate_stddev_radps, 0.0),
      FLEETSLAM_SPOIL(initial_accel_bias_stddev_mps2, 0.0),
      FLEETSLAM_SPOIL(initial_yaw_rate_bias_stddev_radps, 0.0),
      FLEETSLAM_SPOIL(initial_yaw_rate_gain_stddev, 0.0),
      {"geodetic_origin.latitude_deg", [](CtraEkfOptions* o) { o->geodetic_origin = GeodeticPoint{91.0, 0.0, 0.0}; }},
  });
}

// Ground truth of a CTRA drive without side slip: accelerate, turn left, brake while turning right.
struct Truth {
  double t, x, y, theta, v, a, w;
};

std::vector<Truth> Drive(double duration_s, double dt_s, double heading0_rad = 0.3) {
  std::vector<Truth> out;
  Truth s{0.0, 0.0, 0.0, heading0_rad, 5.0, 0.0, 0.0};
  for (int k = 0; s.t <= duration_s + 1e-9; ++k) {
    // Manoeuvres change over 1 s ramps (a real vehicle's jerk and yaw acceleration are finite).
    auto ramp = [&](double t0, double from, double to) { return from + (to - from) * std::clamp(s.t - t0, 0.0, 1.0); };
    s.a = s.t < 12 ? ramp(5, 1.0, 0.0) : ramp(12, 0.0, -0.5);
    s.w = s.t < 12 ? ramp(5, 0.0, 0.15) : ramp(12, 0.15, -0.1);
    out.push_back(s);
    s.x += dt_s * s.v * std::cos(s.theta);
    s.y += dt_s * s.v * std::sin(s.theta);
    s.theta += dt_s * s.w;
    s.v += dt_s * s.a;
    s.t = (k + 1) * dt_s;
  }
  return out;
}

struct Sensors {
  double accel_bias = 0.15, gyro_bias = 0.01, gyro_gain = 1.03;  // true = gain * reading - bias
  double wheel_noise = 0.05, accel_noise = 0.1, gyro_noise = 0.003, gnss_noise = 0.5;
};

constexpr double kSimDt = 0.001;
const GeodeticPoint kOrigin{42.3368, -71.0578, 5.0};

struct Message {
  int64_t stamp_ns;
  int kind;  // 0 imu, 1 wheel, 2 gnss
  Imu imu;
  WheelSpeed wheel;
  GnssFix gnss;
};

// IMU 100 Hz, wheel speed 50 Hz, optional GNSS 1 Hz, all with noise from `seed`.
std::vector<Message> Simulate(const std::vector<Truth>& truth, const Sensors& s, bool gnss, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const LocalEnuConverter enu = *LocalEnuConverter::Create(kOrigin);
  std::vector<Message> out;
  for (size_t k = 0; k < truth.size(); k += 10) {
    const Truth& t = truth[k];
    Message m{SecondsToNanos(t.t) + 1, 0, {}, {}, {}};
    m.imu.linear_acceleration_mps2 = Eigen::Vector3d(t.a + s.accel_bias + s.accel_noise * n(rng),
                                                     t.w * t.v + s.accel_noise * n(rng), 9.81);
    m.imu.angular_velocity_radps = Eigen::Vector3d(0, 0, (t.w + s.gyro_bias) / s.gyro_gain + s.gyro_noise * n(rng));
    out.push_back(m);
    if (k % 20 == 0) {
      Message w{SecondsToNanos(t.t) + 2, 1, {}, {}, {}};
      w.wheel.speed_mps = t.v + s.wheel_noise * n(rng);
      out.push_back(w);
    }
    if (gnss && k % 1000 == 0) {
      Message g{SecondsToNanos(t.t) + 3, 2, {}, {}, {}};
      const GeodeticPoint p = enu.FromEnu({t.x + s.gnss_noise * n(rng), t.y + s.gnss_noise * n(rng), 0.0});
      g.gnss = {p.latitude_deg, p.longitude_deg, p.altitude_m, s.gnss_noise, 1.0, GnssFixType::kSingle};
      out.push_back(g);
    }
  }
  return out;
}

void Feed(CtraEkf* ekf, const Message& m) {
  const auto r = m.kind == 0 ? ekf->AddImu(m.stamp_ns, m.imu)
                 : m.kind == 1 ? ekf->AddWheelSpeed(m.stamp_ns, m.wheel) : ekf->AddGnss(m.stamp_ns, m.gnss);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
}

CtraEkfOptions EnuOptions() {
  CtraEkfOptions o;
  o.geodetic_origin = kOrigin;
  o.initial_position_stddev_m = 50.0;
  o.initial_heading_stddev_rad = kPi;
  return o;
}

TEST(CtraEkfTest, ConvergesOnASimulatedCtraDriveWithBiases) {
  const auto truth = Drive(20.0, kSimDt);
  const auto messages = Simulate(truth, Sensors{}, /*gnss=*/true, 1);
  auto ekf = CtraEkf::Create(EnuOptions());
  ASSERT_TRUE(ekf.ok());
  for (const Message& m : messages) Feed(&*ekf, m);
  const Truth& end = truth.back();
  const auto est = ekf->EstimateAt(SecondsToNanos(end.t));
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  EXPECT_NEAR(est->x(ctra::kX), end.x, 1.0);
  EXPECT_NEAR(est->x(ctra::kY), end.y, 1.0);
  EXPECT_NEAR(NormalizeAngle(est->x(ctra::kTheta) - end.theta), 0.0, 0.03);  // from an unknown start heading
  EXPECT_NEAR(est->x(ctra::kVx), end.v, 0.1);
  EXPECT_NEAR(est->x(ctra::kVy), 0.0, 0.1);
  EXPECT_NEAR(ctra::TrueYawRate(est->x), end.w, 0.01);
  EXPECT_NEAR(est->x(ctra::kBax), 0.15, 0.05);  // accelerometer bias, observable against wheel speed
  EXPECT_GT(ekf->stats().applied, 3000);
  EXPECT_EQ(ekf->stats().rejected_by_gate, 0);
}

TEST(CtraEkfTest, RadarEgoVelocityIsAMeasurement) {
  const auto truth = Drive(10.0, kSimDt);
  std::vector<Message> imu_only;
  for (const Message& m : Simulate(truth, Sensors{}, false, 2)) {
    if (m.kind == 0) imu_only.push_back(m);
  }
  auto ekf = CtraEkf::Create(CtraEkfOptions{});
  ASSERT_TRUE(ekf.ok());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  size_t next_imu = 0;
  for (size_t k = 0; k < truth.size(); k += 72) {  // ARS 408 cycle, 72 ms
    EgoVelocityEstimate e;
    e.stamp_ns = SecondsToNanos(truth[k].t) + 5;
    e.velocity.velocity_vehicle_mps = Eigen::Vector2d(truth[k].v + 0.03 * n(rng), 0.02 * n(rng));
    e.velocity.yaw_rate_radps = truth[k].w + 0.005 * n(rng);
    e.covariance = Eigen::Vector3d(0.03 * 0.03, 0.02 * 0.02, 0.005 * 0.005).asDiagonal();
    while (next_imu < imu_only.size() && imu_only[next_imu].stamp_ns < e.stamp_ns) Feed(&*ekf, imu_only[next_imu++]);
    ASSERT_TRUE(ekf->AddRadarEgoVelocity(e).ok());
  }
  const auto est = ekf->EstimateAt(SecondsToNanos(9.9));
  ASSERT_TRUE(est.ok());
  const Truth& t = truth[9900];
  EXPECT_NEAR(est->x(ctra::kVx), t.v, 0.05);
  EXPECT_NEAR(ctra::TrueYawRate(est->x), t.w, 0.005);
  EXPECT_NEAR(est->x(ctra::kBw), 0.01 * 1.0, 0.01);
}

// A Doppler yaw rate with a systematic error (+0.02 rad/s, about 1.1 deg/s) beside the gyro: fused, the
// filter takes the offset for gyro bias and the yaw rate follows the radar; with radar_yaw_rate_with_gyro
// false only the radar's velocity is fused and the gyro keeps the yaw rate.
TEST(CtraEkfTest, ABiasedDopplerYawRateStaysOutBesideAGyroWhenAsked) {
  const auto truth = Drive(10.0, kSimDt);
  std::vector<Message> imu_only;
  for (const Message& m : Simulate(truth, Sensors{}, false, 2)) {
    if (m.kind == 0) imu_only.push_back(m);
  }
  const auto yaw_rate_error = [&](bool fuse_yaw_rate) {
    CtraEkfOptions options;
    options.radar_yaw_rate_with_gyro = fuse_yaw_rate;
    auto ekf = CtraEkf::Create(options);
    EXPECT_TRUE(ekf.ok());
    size_t next_imu = 0;
    for (size_t k = 0; k < truth.size(); k += 72) {
      EgoVelocityEstimate e;
      e.stamp_ns = SecondsToNanos(truth[k].t) + 5;
      e.velocity.velocity_vehicle_mps = Eigen::Vector2d(truth[k].v, 0.0);
      e.velocity.yaw_rate_radps = truth[k].w + 0.02;
      e.covariance = Eigen::Vector3d(0.03 * 0.03, 0.02 * 0.02, 0.01 * 0.01).asDiagonal();
      while (next_imu < imu_only.size() && imu_only[next_imu].stamp_ns < e.stamp_ns) Feed(&*ekf, imu_only[next_imu++]);
      EXPECT_TRUE(ekf->AddRadarEgoVelocity(e).ok());
    }
    const auto est = ekf->EstimateAt(SecondsToNanos(9.9));
    EXPECT_TRUE(est.ok());
    return std::abs(ctra::TrueYawRate(est->x) - truth[9900].w);
  };
  const double fused = yaw_rate_error(true), gyro_only = yaw_rate_error(false);
  EXPECT_GT(fused, 0.01);
  EXPECT_LT(gyro_only, 0.005);
}

TEST(CtraEkfTest, LateMessagesWithinTheWindowGiveTheInOrderResult) {
  const auto truth = Drive(8.0, kSimDt);
  const auto messages = Simulate(truth, Sensors{}, true, 4);
  std::vector<Message> shuffled = messages;
  std::mt19937 rng(5);
  // Delay every wheel speed and GNSS message by up to 0.3 s (a slower bus), keeping IMU on time.
  std::vector<std::pair<int64_t, Message>> arrival;
  std::uniform_real_distribution<double> delay(0.0, 0.3);
  for (const Message& m : messages) arrival.emplace_back(m.stamp_ns + (m.kind ? SecondsToNanos(delay(rng)) : 0), m);
  std::stable_sort(arrival.begin(), arrival.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  auto in_order = CtraEkf::Create(EnuOptions());
  auto late = CtraEkf::Create(EnuOptions());
  ASSERT_TRUE(in_order.ok() && late.ok());
  for (const Message& m : messages) Feed(&*in_order, m);
  for (const auto& [t, m] : arrival) Feed(&*late, m);
  EXPECT_GT(late->stats().late_inserted, 100);
  const int64_t t_end = messages.back().stamp_ns;
  const auto a = in_order->EstimateAt(t_end), b = late->EstimateAt(t_end);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((a->x - b->x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a->P - b->P).cwiseAbs().maxCoeff(), 1e-9);
  // Beyond the window: refused, counted, state untouched.
  const auto old = late->AddWheelSpeed(t_end - SecondsToNanos(2.0), WheelSpeed{3.0});
  EXPECT_EQ(old.status().code(), StatusCode::kOutOfRange);
  EXPECT_EQ(late->stats().refused_too_old, 1);
}

TEST(CtraEkfTest, GnssOutlierIsGatedAndBadInputIsAnError) {
  const auto truth = Drive(6.0, kSimDt);
  auto ekf = CtraEkf::Create(EnuOptions());
  ASSERT_TRUE(ekf.ok());
  for (const Message& m : Simulate(truth, Sensors{}, true, 6)) Feed(&*ekf, m);
  const LocalEnuConverter enu = *LocalEnuConverter::Create(kOrigin);
  const Truth& end = truth.back();
  const GeodeticPoint far = enu.FromEnu({end.x + 80.0, end.y, 0.0});
  const int64_t t = SecondsToNanos(end.t) + 10;
  const auto before = ekf->EstimateAt(t);
  const auto r = ekf->AddGnss(t, {far.latitude_deg, far.longitude_deg, 0.0, 0.5, 1.0, GnssFixType::kSingle});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, UpdateOutcome::kRejectedByGate);
  EXPECT_EQ(ekf->stats().rejected_by_gate, 1);
  EXPECT_LT((ekf->EstimateAt(t)->x - before->x).norm(), 1e-12);
  EXPECT_EQ(ekf->AddWheelSpeed(t, WheelSpeed{std::nan("")}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ekf->AddGnss(t, GnssFix{0, 0, 0, 1, 1, GnssFixType::kNone}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ekf->RelativeMotion(t, t - 1).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ekf->EstimateAt(t + SecondsToNanos(5.0)).status().code(), StatusCode::kOutOfRange);
}

TEST(CtraEkfTest, GatingDoesNotLockASensorOutForGood) {
  // The filter is told the vehicle stands still; then the wheel speed suddenly reads 12 m/s and keeps doing
  // so (e.g. the filter was started while the vehicle was moving). After max_consecutive_gated rejections
  // the next reading is applied ungated and the filter follows.
  CtraEkfOptions options;
  options.initial_speed_stddev_mps = 0.05;
  options.process_noise.jerk_x_mps3 = 0.1;
  auto ekf = CtraEkf::Create(options);
  ASSERT_TRUE(ekf.ok());
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(ekf->AddWheelSpeed(SecondsToNanos(0.02 * k), WheelSpeed{0.0}).ok());
  int gated = 0;
  for (int k = 100; k < 200; ++k) {
    const auto r = ekf->AddWheelSpeed(SecondsToNanos(0.02 * k), WheelSpeed{12.0});
    ASSERT_TRUE(r.ok());
    gated += *r == UpdateOutcome::kRejectedByGate;
  }
  EXPECT_EQ(gated, options.max_consecutive_gated);
  EXPECT_EQ(ekf->stats().forced_after_gating, 1);
  EXPECT_NEAR(ekf->EstimateAt(SecondsToNanos(0.02 * 199))->x(ctra::kVx), 12.0, 0.2);
}

TEST(CtraEkfTest, AGatedRadarEstimateIsNeverForcedWhileWheelSpeedIsFused) {
  // Wheels read 10 m/s; the Doppler fit has locked onto a passing bus and reports 0 m/s with a confident
  // covariance for 2 s (28 cycles, more than max_consecutive_gated): every one is gated, none forced in.
  auto ekf = CtraEkf::Create(CtraEkfOptions{});
  ASSERT_TRUE(ekf.ok());
  int gated = 0;
  for (int k = 0; k < 200; ++k) {
    const int64_t t = SecondsToNanos(0.02 * k);
    ASSERT_TRUE(ekf->AddWheelSpeed(t, WheelSpeed{10.0}).ok());
    if (k >= 100 && k % 4 == 0) {
      EgoVelocityEstimate e;
      e.stamp_ns = t + 1;
      e.covariance = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
      const auto r = ekf->AddRadarEgoVelocity(e);
      ASSERT_TRUE(r.ok());
      gated += *r == UpdateOutcome::kRejectedByGate;
    }
  }
  EXPECT_EQ(gated, 25);
  EXPECT_EQ(ekf->stats().forced_after_gating, 0);
  EXPECT_NEAR(ekf->EstimateAt(SecondsToNanos(0.02 * 199))->x(ctra::kVx), 10.0, 0.1);
}

TEST(CtraEkfTest, RelativeMotionMatchesTruthWithConsistentCovariance) {
  // Wheel speed + IMU only (no absolute reference): the relative motion over 4 s drifts, and its covariance
  // must describe that drift. Monte Carlo over noise seeds: the mean NEES of a consistent 3-dof estimate is 3.
  // The process noise is matched to the simulated drive (constant acceleration and yaw rate between t0 and
  // t1, no model error), so that the test checks the cross-covariance algebra, not the tuning.
  CtraEkfOptions options;
  options.process_noise.jerk_x_mps3 = options.process_noise.jerk_y_mps3 = 0.3;
  options.process_noise.yaw_acceleration_radps2 = 0.05;
  options.process_noise.position_m_per_sqrt_s = options.process_noise.heading_rad_per_sqrt_s = 1e-4;
  options.process_noise.velocity_mps_per_sqrt_s = 1e-3;
  options.imu_accel_stddev_mps2 = 0.1;
  options.imu_gyro_stddev_radps = 0.003;
  options.wheel_speed_stddev_mps = 0.05;
  options.zero_lateral_speed_stddev_mps = 0.02;
  const auto truth = Drive(12.0, kSimDt);
  const double t0 = 6.0, t1 = 10.0;
  const Truth& a = truth[6000];
  const Truth& b = truth[10000];
  const Rigid2d truth_0_1 = Rigid2d({a.x, a.y}, a.theta).inverse() * Rigid2d({b.x, b.y}, b.theta);
  double nees = 0.0, naive_trace_ratio = 0.0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    auto ekf = CtraEkf::Create(options);
    ASSERT_TRUE(ekf.ok());
    for (const Message& m : Simulate(truth, Sensors{}, false, 100 + trial)) Feed(&*ekf, m);
    const auto rel = ekf->RelativeMotion(SecondsToNanos(t0), SecondsToNanos(t1));
    ASSERT_TRUE(rel.ok()) << rel.status().ToString();
    const Eigen::Vector3d e(rel->T_0_1.x_m() - truth_0_1.x_m(), rel->T_0_1.y_m() - truth_0_1.y_m(),
                            NormalizeAngle(rel->T_0_1.yaw_rad() - truth_0_1.yaw_rad()));
    nees += e.dot(rel->covariance.inverse() * e);
    // Treating the two poses as independent would overstate the uncertainty: their errors are correlated.
    const auto p0 = ekf->EstimateAt(SecondsToNanos(t0)), p1 = ekf->EstimateAt(SecondsToNanos(t1));
    naive_trace_ratio += (p0->P.topLeftCorner<2, 2>() + p1->P.topLeftCorner<2, 2>()).trace() /
                         rel->covariance.topLeftCorner<2, 2>().trace();
  }
  RecordProperty("mean_nees", std::to_string(nees / trials));
  std::printf("relative motion over 4 s: mean NEES %.2f (3 = consistent) over %d trials\n", nees / trials, trials);
  EXPECT_GT(nees / trials, 1.5);
  EXPECT_LT(nees / trials, 5.0);
  EXPECT_GT(naive_trace_ratio / trials, 2.0);
  auto ekf = CtraEkf::Create(CtraEkfOptions{});
  for (const Message& m : Simulate(truth, Sensors{}, false, 7)) Feed(&*ekf, m);
  const auto zero = ekf->RelativeMotion(SecondsToNanos(t0), SecondsToNanos(t0));
  ASSERT_TRUE(zero.ok());
  EXPECT_LT(zero->covariance.norm(), 1e-12);
  EXPECT_LT(zero->T_0_1.translation().norm(), 1e-12);
  EXPECT_NEAR(ekf->RelativeMotion(SecondsToNanos(t0), SecondsToNanos(t1))->T_0_1.x_m(), truth_0_1.x_m(), 1.0);
}

}  // namespace
}  // namespace fleetslam
