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

struct Hit {
  double range_m = 0.0;
  double rcs_dbsm = 0.0;
  double incidence_cos = 1.0;
  Eigen::Vector2d target_velocity_world = Eigen::Vector2d::Zero();
  bool moving = false;
};

// Ray against an oriented box (the four sides of a mover at time t).
std::optional<Hit> CastMover(const Mover& m, double t_s, const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                             double max_range_m) {
  const PathPoint p = m.At(t_s);
  World box;
  const Rigid2d& T = p.T_world_vehicle;
  const double hl = 0.5 * m.length_m, hw = 0.5 * m.width_m;
  const Eigen::Vector2d c[4] = {T * Eigen::Vector2d(hl, hw), T * Eigen::Vector2d(-hl, hw), T * Eigen::Vector2d(-hl, -hw),
                                T * Eigen::Vector2d(hl, -hw)};
  for (int i = 0; i < 4; ++i) box.walls.push_back({c[i], c[(i + 1) % 4], m.rcs_dbsm});
  const auto h = box.Cast(o, d, max_range_m);
  if (!h) return std::nullopt;
  const Eigen::Vector2d heading(std::cos(T.yaw_rad()), std::sin(T.yaw_rad()));
  return Hit{h->range_m, h->rcs_dbsm, h->incidence_cos, m.speed_mps * heading, m.speed_mps > 0.05};
}

class VehicleSimulator {
 public:
  VehicleSimulator(const Scenario& scenario, const SimVehicle& v, uint64_t seed)
      : scenario_(scenario), v_(v), rng_(seed), frame_(*LocalEnuConverter::Create(scenario.origin)) {
    errors_.wheel_scale = 1.0 + 0.005 * Noise(1.0);
    errors_.yaw_rate_bias_radps = 0.002 * Noise(1.0);
    errors_.yaw_rate_gain = 1.0 + 0.01 * Noise(1.0);
  }

  void Run(std::vector<std::pair<int64_t, SensorMessage>>* out, std::vector<StampedPose2d>* truth) {
    const int64_t end_ns = SecondsToNanos(scenario_.duration_s);
    // Each sensor runs at its own rate with its own phase.
    struct Stream {
      int64_t period_ns;
      int64_t next_ns;
      int radar;  // -1 wheel, -2 imu, -3 gnss, -4 truth
    };
    std::vector<Stream> streams = {{20'000'000, 0, -1}, {10'000'000, 3'000'000, -2}, {10'000'000, 0, -4}};
    if (scenario_.gnss) streams.push_back({1'000'000'000, 500'000'000, -3});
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
        case -3:
          if (InDropout(NanosToSeconds(t))) continue;
          m.payload = MakeGnss(t);
          break;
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
  bool InDropout(double t_s) const {
    for (const auto& [a, b] : scenario_.gnss_dropouts_s) {
      if (t_s >= a && t_s < b) return true;
    }
    return false;
  }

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
    const GeodeticPoint g = frame_.FromEnu(Eigen::Vector3d(antenna.x() + Noise(1.5), antenna.y() + Noise(1.5), Noise(3.0)));
    return GnssFix{g.latitude_deg, g.longitude_deg, g.altitude_m, 1.5, 3.0, GnssFixType::kSingle};
  }

  std::optional<Hit> Cast(double t_s, const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_range_m) const {
    std::optional<Hit> best;
    if (const auto h = scenario_.world.Cast(o, d, max_range_m)) best = Hit{h->range_m, h->rcs_dbsm, h->incidence_cos, Eigen::Vector2d::Zero(), false};
    for (const Mover& m : scenario_.movers) {
      const auto h = CastMover(m, t_s, o, d, best ? best->range_m : max_range_m);
      if (h && (!best || h->range_m < best->range_m)) best = h;
    }
    return best;
  }

  RadarScan MakeScan(int64_t t, const RadarMount& mount) {
    const double t_s = NanosToSeconds(t);
    const PathPoint p = PoseAt(t);
    const Rigid2d T_world_sensor = p.T_world_vehicle * mount.T_vehicle_sensor_2d();
    // Sensor velocity from the rigid-body relation v_P = v_O + w x r_P (seed 003 eq. 4.14).
    const double w = v_.speed_mps * p.curvature_1pm;
    const Eigen::Vector2d r = mount.T_vehicle_sensor_2d().translation();
    const Eigen::Vector2d v_vehicle(v_.speed_mps - w * r.y(), w * r.x());
    const Eigen::Vector2d v_sensor_world = p.T_world_vehicle.rotation() * v_vehicle;
    const bool is_ars = mount.model == RadarModel::kContinentalArs408;
    const std::size_t max_detections = is_ars ? 250 : 64;
    const double beam_step_rad = is_ars ? 0.25 * kPi / 180.0 : 1.0 * kPi / 180.0;

    RadarScan scan;
    scan.sensor_id = mount.sensor_id;
    const double half = 0.5 * mount.azimuth_fov_rad;
    auto room = [&] { return scan.detections.size() < max_detections; };
    for (double az = -half; az <= half && room(); az += beam_step_rad) {
      const Eigen::Vector2d dir_world = T_world_sensor.rotation() * Eigen::Vector2d(std::cos(az), std::sin(az));
      const auto hit = Cast(t_s, T_world_sensor.translation(), dir_world, mount.max_range_m);
      if (!hit || hit->range_m < mount.min_range_m) continue;
      // Detection probability falls with range and with grazing incidence (flat walls return sparsely).
      const double pd = (hit->moving ? 0.6 : 0.35) * (1.0 - hit->range_m / mount.max_range_m) * std::pow(hit->incidence_cos, 0.5);
      if (Uniform() > pd) continue;
      // Range rate of a target moving with v_t seen from a sensor moving with v_s: -(v_s - v_t) . u (seed 003 eq. 4.15).
      const double range_rate = -(v_sensor_world - hit->target_velocity_world).dot(dir_world);
      scan.detections.push_back(MakeDetection(mount, hit->range_m, az, hit->rcs_dbsm, range_rate, Kind::kReal, hit->moving));
      // Double bounce (target -> own vehicle -> target): a ghost at twice the range and range rate.
      if (hit->rcs_dbsm >= 10.0 && 2.0 * hit->range_m < mount.max_range_m && Uniform() < 0.03 && room()) {
        scan.detections.push_back(MakeDetection(mount, 2.0 * hit->range_m, az, hit->rcs_dbsm - 10.0, 2.0 * range_rate,
                                                Kind::kGhost, hit->moving));
      }
    }
    // Clutter: a few false detections anywhere in the field of view, with unrelated range rates.
    const int clutter = static_cast<int>(std::floor(Uniform() * 3.0));
    for (int i = 0; i < clutter && room(); ++i) {
      const double range = mount.min_range_m + Uniform() * (mount.max_range_m - mount.min_range_m);
      scan.detections.push_back(MakeDetection(mount, range, (2.0 * Uniform() - 1.0) * half, -5.0 + Noise(5.0), Noise(8.0),
                                              Kind::kClutter, false));
    }
    // Interference from another radar: now and then a burst of detections with implausible range rates.
    if (Uniform() < 0.01) {
      const int burst = 5 + static_cast<int>(Uniform() * 10.0);
      for (int i = 0; i < burst && room(); ++i) {
        const double range = mount.min_range_m + Uniform() * (mount.max_range_m - mount.min_range_m);
        scan.detections.push_back(MakeDetection(mount, range, (2.0 * Uniform() - 1.0) * half, 0.0,
                                                (Uniform() < 0.5 ? -1.0 : 1.0) * (40.0 + 40.0 * Uniform()),
                                                Kind::kInterference, false));
      }
    }
    return scan;
  }

  enum class Kind { kReal, kGhost, kClutter, kInterference };

  RadarDetection MakeDetection(const RadarMount& mount, double range_m, double az, double rcs, double range_rate,
                               Kind kind, bool moving) {
    RadarDetection d;
    d.range_m = std::clamp(range_m + Noise(mount.range_rms_m), mount.min_range_m, mount.max_range_m);
    d.azimuth_rad = std::clamp(az + Noise(mount.azimuth_rms_rad), -0.5 * mount.azimuth_fov_rad, 0.5 * mount.azimuth_fov_rad);
    d.range_rate_mps = std::clamp(range_rate + Noise(mount.range_rate_rms_mps), -199.0, 199.0);
    d.rcs_dbsm = std::clamp(rcs + Noise(2.0), -99.0, 99.0);
    if (mount.model == RadarModel::kContinentalArs408) {
      // ClusterAmbigState: 1 ambiguous, 3 unambiguous, 4 stationary candidate; ClusterInvalidState: 0 valid,
      // 1 low RCS, 4 valid with low RCS, 6 high mirror probability, 14 high multi-target probability.
      Ars408Cluster a;
      switch (kind) {
        case Kind::kReal:
          a.ambig_state = moving ? 3u : (Uniform() < 0.9 ? 4u : 3u);
          a.invalid_state = Uniform() < 0.93 ? 0u : (Uniform() < 0.5 ? 4u : 14u);
          break;
        case Kind::kGhost:
          a.ambig_state = 3u;
          a.invalid_state = Uniform() < 0.5 ? 6u : 0u;
          break;
        case Kind::kClutter:
        case Kind::kInterference:
          a.ambig_state = Uniform() < 0.7 ? 1u : 3u;
          a.invalid_state = Uniform() < 0.7 ? 1u : 0u;
          break;
      }
      a.dyn_prop = moving ? 0u : 1u;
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
  LocalEnuConverter frame_;  // scenario origins are valid by construction
  OdometryErrors errors_;
};

}  // namespace

std::vector<Eigen::Vector2d> RoadEdge(const Road& road, int side, double step_m) {
  std::vector<Eigen::Vector2d> edge;
  const double len = road.centreline.length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  for (int i = 0; i <= n; ++i) {
    double s = len * i / n;
    if (!road.closed && i == n) s = len - 1e-9;  // do not wrap round an open road
    const Rigid2d T = road.centreline.At(s).T_world_vehicle;
    edge.push_back(T * Eigen::Vector2d(0.0, side * 0.5 * road.width_m));
  }
  return edge;
}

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
  for (const Mover& m : scenario.movers) {
    auto& track = out.mover_tracks.emplace_back();
    for (double t = 0.0; t <= scenario.duration_s; t += 0.1) {
      track.push_back({kStartNs + SecondsToNanos(t), m.At(t).T_world_vehicle});
    }
  }
  return out;
}

}  // namespace fleetslam::sim
