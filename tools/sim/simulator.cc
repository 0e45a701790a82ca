#include "tools/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/geo/local_enu.h"

namespace fleetslam::sim {
namespace {

constexpr int64_t kStartNs = 1'700'000'000'000'000'000;  // a fixed epoch so logs are reproducible

// Error model of one vehicle's odometry sensors (seed 003 section 4.3: biases and a yaw-rate gain error).
struct OdometryErrors {
  double wheel_scale = 1.0;
  double yaw_rate_bias_radps = 0.0;
  double yaw_rate_gain = 1.0;
};

class VehicleSimulator {
 public:
  VehicleSimulator(const Scenario& scenario, const SimVehicle& v, uint64_t seed)
      : scenario_(scenario), v_(v), rng_(seed), frame_(scenario.origin) {
    std::normal_distribution<double> n(0.0, 1.0);
    errors_.wheel_scale = 1.0 + 0.005 * n(rng_);
    errors_.yaw_rate_bias_radps = 0.002 * n(rng_);
    errors_.yaw_rate_gain = 1.0 + 0.01 * n(rng_);
  }

  void Run(std::vector<std::pair<int64_t, SensorMessage>>* out, std::vector<StampedPose2d>* truth) {
    const int64_t end_ns = SecondsToNanos(scenario_.duration_s);
    // Each sensor runs at its own rate with its own phase.
    struct Stream {
      int64_t period_ns;
      int64_t next_ns;
      int radar;  // -1 wheel, -2 imu, -3 gnss, -4 truth
    };
    std::vector<Stream> streams = {{20'000'000, 0, -1}, {10'000'000, 3'000'000, -2}, {1'000'000'000, 500'000'000, -3},
                                   {10'000'000, 0, -4}};
    for (std::size_t i = 0; i < v_.vehicle.rig.radars.size(); ++i) {
      const auto& m = v_.vehicle.rig.radars[i];
      streams.push_back({SecondsToNanos(m.cycle_time_s), SecondsToNanos(0.011 * static_cast<double>(i)), static_cast<int>(i)});
    }
    for (;;) {
      auto it = std::min_element(streams.begin(), streams.end(),
                                 [](const Stream& a, const Stream& b) { return a.next_ns < b.next_ns; });
      if (it->next_ns > end_ns) break;
      const int64_t t = it->next_ns;
      it->next_ns += it->period_ns;
      SensorMessage m;
      m.stamp_ns = kStartNs + t;
      switch (it->radar) {
        case -1: m.payload = WheelSpeed{v_.speed_mps * errors_.wheel_scale + Noise(0.02)}; break;
        case -2: m.payload = MakeImu(t); break;
        case -3: m.payload = MakeGnss(t); break;
        case -4: truth->push_back({kStartNs + t, PoseAt(t).T_world_vehicle}); continue;
        default: m.payload = MakeScan(t, v_.vehicle.rig.radars[static_cast<std::size_t>(it->radar)]); break;
      }
      out->emplace_back(m.stamp_ns, std::move(m));
    }
  }

 private:
  double Noise(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng_); }
  double Uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  PathPoint PoseAt(int64_t t_ns) const { return v_.path.At(v_.start_s_m + v_.speed_mps * NanosToSeconds(t_ns)); }

  Imu MakeImu(int64_t t) {
    const PathPoint p = PoseAt(t);
    const double yaw_rate = v_.speed_mps * p.curvature_1pm;
    Imu imu;
    imu.angular_velocity_radps.z() = yaw_rate * errors_.yaw_rate_gain + errors_.yaw_rate_bias_radps + Noise(0.003);
    imu.linear_acceleration_mps2 = Eigen::Vector3d(Noise(0.05), v_.speed_mps * yaw_rate + Noise(0.05), 9.81 + Noise(0.05));
    return imu;
  }

  GnssFix MakeGnss(int64_t t) {
    const Rigid2d T = PoseAt(t).T_world_vehicle;
    const Eigen::Vector2d antenna = T * v_.vehicle.rig.gnss_antenna_vehicle_m.head<2>();
    const GeodeticOrigin g = frame_.ToGeodetic(Eigen::Vector3d(antenna.x() + Noise(1.5), antenna.y() + Noise(1.5), Noise(3.0)));
    return GnssFix{g.latitude_deg, g.longitude_deg, g.altitude_m, 1.5, 3.0, GnssFixType::kSingle};
  }

  RadarScan MakeScan(int64_t t, const RadarMount& mount) {
    const PathPoint p = PoseAt(t);
    const Rigid2d T_world_sensor = p.T_world_vehicle * mount.T_vehicle_sensor_2d();
    // Sensor velocity from the rigid-body relation v_P = v_O + w x r_P (seed 003 eq. 4.14), in the sensor frame.
    const double w = v_.speed_mps * p.curvature_1pm;
    const Eigen::Vector2d r = mount.T_vehicle_sensor_2d().translation();
    const Eigen::Vector2d v_vehicle(v_.speed_mps - w * r.y(), w * r.x());
    const Eigen::Vector2d v_sensor = mount.T_vehicle_sensor_2d().rotation().transpose() * v_vehicle;
    const bool is_ars = mount.model == RadarModel::kContinentalArs408;
    const std::size_t max_detections = is_ars ? 250 : 64;
    const double beam_step_rad = is_ars ? 0.25 * kPi / 180.0 : 1.0 * kPi / 180.0;

    RadarScan scan;
    scan.sensor_id = mount.sensor_id;
    const double half = 0.5 * mount.azimuth_fov_rad;
    for (double az = -half; az <= half && scan.detections.size() < max_detections; az += beam_step_rad) {
      const Eigen::Vector2d dir_sensor(std::cos(az), std::sin(az));
      const Eigen::Vector2d dir_world = T_world_sensor.rotation() * dir_sensor;
      const auto hit = scenario_.world.Cast(T_world_sensor.translation(), dir_world, mount.max_range_m);
      if (!hit || hit->range_m < mount.min_range_m) continue;
      // Detection probability falls with range and with grazing incidence (flat walls return sparsely).
      const double pd = 0.35 * (1.0 - hit->range_m / mount.max_range_m) * std::pow(hit->incidence_cos, 0.5);
      if (Uniform() > pd) continue;
      scan.detections.push_back(MakeDetection(mount, hit->range_m, az, hit->rcs_dbsm, -v_sensor.dot(dir_sensor), true));
    }
    // Clutter: a few false detections anywhere in the field of view, with unrelated range rates.
    const int clutter = static_cast<int>(std::floor(Uniform() * 3.0));
    for (int i = 0; i < clutter && scan.detections.size() < max_detections; ++i) {
      const double range = mount.min_range_m + Uniform() * (mount.max_range_m - mount.min_range_m);
      scan.detections.push_back(MakeDetection(mount, range, (2.0 * Uniform() - 1.0) * half, -5.0 + Noise(5.0),
                                              Noise(8.0), false));
    }
    return scan;
  }

  RadarDetection MakeDetection(const RadarMount& mount, double range_m, double az, double rcs, double range_rate,
                               bool real) {
    RadarDetection d;
    d.range_m = std::clamp(range_m + Noise(mount.range_rms_m), mount.min_range_m, mount.max_range_m);
    d.azimuth_rad = std::clamp(az + Noise(mount.azimuth_rms_rad), -0.5 * mount.azimuth_fov_rad, 0.5 * mount.azimuth_fov_rad);
    d.range_rate_mps = range_rate + Noise(mount.range_rate_rms_mps);
    d.rcs_dbsm = rcs + Noise(2.0);
    if (mount.model == RadarModel::kContinentalArs408) {
      Ars408Cluster a;
      // Real targets: mostly "stationary candidate" (4) and valid (0); clutter: mostly ambiguous / invalid.
      a.ambig_state = real ? (Uniform() < 0.9 ? 4u : 3u) : (Uniform() < 0.7 ? 1u : 3u);
      a.invalid_state = real ? (Uniform() < 0.95 ? 0u : 4u) : (Uniform() < 0.7 ? 1u : 0u);
      a.is_quality_valid = 1;
      a.x_rms_m = mount.range_rms_m;
      a.y_rms_m = mount.range_rms_m;
      d.ars408 = a;
    }
    return d;
  }

  const Scenario& scenario_;
  const SimVehicle& v_;
  std::mt19937_64 rng_;
  LocalEnuFrame frame_;
  OdometryErrors errors_;
};

}  // namespace

SimOutput Simulate(const Scenario& scenario, uint64_t seed) {
  SimOutput out;
  std::vector<std::pair<int64_t, SimRecord>> all;
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    const SimVehicle& v = scenario.vehicles[i];
    std::vector<std::pair<int64_t, SensorMessage>> messages;
    VehicleSimulator sim(scenario, v, seed * 7919 + i);
    sim.Run(&messages, &out.truth[v.vehicle.vehicle_id]);
    uint64_t seq = 0;
    for (auto& [t, m] : messages) {
      m.seq = ++seq;
      all.push_back({t, SimRecord{v.vehicle.vehicle_id, std::move(m)}});
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  out.records.reserve(all.size());
  for (auto& [t, r] : all) out.records.push_back(std::move(r));
  return out;
}

}  // namespace fleetslam::sim
