#include "core/dataset/carmen_odometry.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/math.h"

namespace fleetslam {
namespace {

constexpr double kGravityMps2 = 9.81;
constexpr double kMinStepS = 0.2;

// rot1, trans, rot2 of Probabilistic Robotics section 5.4, from scan a to scan b (trans < 0: backing up).
struct Motion {
  double rot1_rad = 0.0, trans_m = 0.0, rot2_rad = 0.0;
};

Motion RelativeMotion(const CarmenScan& a, const CarmenScan& b) {
  const double c = std::cos(a.theta_rad), s = std::sin(a.theta_rad);
  const double dx = c * (b.x_m - a.x_m) + s * (b.y_m - a.y_m);
  const double dy = -s * (b.x_m - a.x_m) + c * (b.y_m - a.y_m);
  const double dtheta = NormalizeAngle(b.theta_rad - a.theta_rad);
  Motion m;
  m.trans_m = std::hypot(dx, dy);
  if (m.trans_m > 1e-9) {
    m.rot1_rad = std::atan2(dy, dx);
    if (std::abs(m.rot1_rad) > 0.5 * kPi) {
      m.trans_m = -m.trans_m;
      m.rot1_rad = NormalizeAngle(m.rot1_rad - kPi);
    }
  }
  m.rot2_rad = NormalizeAngle(dtheta - m.rot1_rad);
  return m;
}

// The shortest interval in which the three phases (1/4, 1/2, 1/4 of it) stay within the rates.
double MinInterval(const Motion& m, double max_speed_mps, double max_yaw_rate_radps) {
  return std::max({kMinStepS, 2.0 * std::abs(m.trans_m) / max_speed_mps,
                   4.0 * std::max(std::abs(m.rot1_rad), std::abs(m.rot2_rad)) / max_yaw_rate_radps});
}

int64_t SecondsToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

}  // namespace

StatusOr<CarmenTiming> CarmenScanTimes(const std::vector<CarmenScan>& scans) {
  CarmenTiming timing;
  if (scans.empty()) return timing;
  for (const CarmenScan& s : scans) {
    if (!(s.stamp_s > 0.0 && s.stamp_s < 1e10)) {
      return InvalidArgument("line " + std::to_string(s.line) + ": ipc_time must be in (0, 1e10) s");
    }
  }
  size_t increasing = 0;
  for (size_t i = 1; i < scans.size(); ++i) increasing += scans[i].stamp_s > scans[i - 1].stamp_s ? 1 : 0;
  timing.rebuilt = scans.size() > 1 && 10 * increasing < 9 * (scans.size() - 1);
  const double max_speed_mps = timing.rebuilt ? 0.5 : 1.5;
  const double max_yaw_rate_radps = timing.rebuilt ? 0.5 : 3.0;
  std::vector<double> t(scans.size());
  t[0] = scans[0].stamp_s;
  for (size_t i = 1; i < scans.size(); ++i) {
    const double earliest = t[i - 1] + MinInterval(RelativeMotion(scans[i - 1], scans[i]), max_speed_mps,
                                                   max_yaw_rate_radps);
    t[i] = timing.rebuilt ? earliest : std::max(scans[i].stamp_s, earliest);
    if (!timing.rebuilt && t[i] != scans[i].stamp_s) ++timing.raised_stamps;
  }
  if (t.back() - t.front() > 1e5) return InvalidArgument("the scans span more than 10^5 s");
  for (double s : t) timing.scan_stamps_ns.push_back(SecondsToNs(s));
  return timing;
}

CarmenOdometry MakeCarmenOdometry(const std::vector<CarmenScan>& scans, const std::vector<int64_t>& stamps_ns,
                                  const CarmenOdometryOptions& o) {
  CarmenOdometry odometry;
  if (scans.size() < 2 || stamps_ns.size() != scans.size()) return odometry;
  const bool noisy = o.seed != 0;
  std::mt19937 random(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto draw_signed = [&](double lo, double hi) {
    const double magnitude = lo + (hi - lo) * uniform(random);
    return uniform(random) < 0.5 ? -magnitude : magnitude;
  };
  const double deg = kPi / 180.0;
  if (noisy) {
    odometry.scale_error = draw_signed(o.scale_error_min, o.scale_error_max);
    odometry.gyro_bias_radps = draw_signed(o.gyro_bias_min_degps, o.gyro_bias_max_degps) * deg;
  }
  double bias_radps = odometry.gyro_bias_radps;
  auto noise = [&](double stddev) { return noisy ? stddev * normal(random) : 0.0; };

  double previous_v_mps = 0.0;
  auto emit = [&](int64_t stamp_ns, double v_mps, double w_radps, double step_s) {
    CarmenOdometrySample sample;
    sample.stamp_ns = stamp_ns;
    sample.wheel_speed.speed_mps = (1.0 + odometry.scale_error) * v_mps + noise(o.speed_noise_mps);
    sample.imu.angular_velocity_radps.z() = w_radps + bias_radps + noise(o.gyro_noise_degps * deg);
    sample.imu.linear_acceleration_mps2 =
        Eigen::Vector3d((v_mps - previous_v_mps) / step_s + noise(o.accel_noise_mps2),
                        v_mps * w_radps + noise(o.accel_noise_mps2), kGravityMps2 + noise(o.accel_noise_mps2));
    if (noisy) bias_radps += o.gyro_bias_walk_degps_per_sqrt_s * deg * std::sqrt(step_s) * normal(random);
    previous_v_mps = v_mps;
    odometry.samples.push_back(sample);
  };

  for (size_t i = 0; i + 1 < scans.size(); ++i) {
    const Motion m = RelativeMotion(scans[i], scans[i + 1]);
    const int64_t t0 = stamps_ns[i], t1 = stamps_ns[i + 1];
    const double dt_s = 1e-9 * static_cast<double>(t1 - t0);
    int steps = std::max(4, static_cast<int>(std::lround(dt_s * o.rate_hz)));
    steps = 4 * ((steps + 3) / 4);
    const double step_s = dt_s / steps;
    const int quarter = steps / 4;
    // Phase p (rot1, drive, rot2) of n steps: step j's value is the step average of a raised-cosine
    // profile sin^2(pi tau), so rates start and end at zero and the steps still sum to the phase's motion.
    auto profile = [&](double amount, int j, int n) {
      const double a = static_cast<double>(j) / n, b = static_cast<double>(j + 1) / n;
      const double mean_of_sin2 = 0.5 - (std::sin(2.0 * kPi * b) - std::sin(2.0 * kPi * a)) / (4.0 * kPi * (b - a));
      return amount / (n * step_s) * 2.0 * mean_of_sin2;
    };
    for (int k = 0; k < steps; ++k) {
      const int64_t stamp = t0 + static_cast<int64_t>(std::llround(1e9 * step_s * k));
      if (k < quarter) {
        emit(stamp, 0.0, profile(m.rot1_rad, k, quarter), step_s);
      } else if (k < 3 * quarter) {
        emit(stamp, profile(m.trans_m, k - quarter, 2 * quarter), 0.0, step_s);
      } else {
        emit(stamp, 0.0, profile(m.rot2_rad, k - 3 * quarter, quarter), step_s);
      }
    }
  }
  // Stopped at the last scan.
  emit(stamps_ns.back(), 0.0, 0.0, 1.0 / o.rate_hz);
  return odometry;
}

}  // namespace fleetslam
