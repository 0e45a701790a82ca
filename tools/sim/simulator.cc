#include "tools/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/geo/local_enu.h"
#include "tools/sim/lidar_model.h"
#include "tools/sim/radar_model.h"
#include "tools/sim/random.h"

namespace fleetslam::sim {

Mover AsMover(const SimVehicle& v) {
  Mover m;
  m.kind = "vehicle:" + v.vehicle.vehicle_id;
  m.path = v.path;
  m.start_s_m = v.start_s_m;
  m.speed_mps = v.speed_mps;
  m.profile = v.profile;
  m.length_m = v.length_m;
  m.width_m = v.width_m;
  m.rcs_dbsm = v.rcs_dbsm;
  m.center_offset_m = v.center_offset_m;
  return m;
}

namespace {

constexpr int64_t kStartNs = 1'700'000'000'000'000'000;  // a fixed epoch so logs are reproducible

// Error model of one vehicle's odometry sensors (seed 003 section 4.3: biases and a yaw-rate gain error).
struct OdometryErrors {
  double wheel_scale = 1.0;
  double yaw_rate_bias_radps = 0.0;
  double yaw_rate_gain = 1.0;
};

MovingBox BoxAt(const Mover& m, double t_s) {
  const Rigid2d T = m.At(t_s).T_world_vehicle;
  const double c = m.center_offset_m, hl = 0.5 * m.length_m, hw = 0.5 * m.width_m;
  MovingBox box;
  box.corners_m[0] = T * Eigen::Vector2d(c + hl, hw);
  box.corners_m[1] = T * Eigen::Vector2d(c - hl, hw);
  box.corners_m[2] = T * Eigen::Vector2d(c - hl, -hw);
  box.corners_m[3] = T * Eigen::Vector2d(c + hl, -hw);
  box.velocity_mps = m.SpeedAt(t_s) * Eigen::Vector2d(std::cos(T.yaw_rad()), std::sin(T.yaw_rad()));
  box.rcs_dbsm = m.rcs_dbsm;
  return box;
}

class VehicleSimulator {
 public:
  VehicleSimulator(const Scenario& scenario, const SimVehicle& v, std::vector<Mover> movers, uint64_t seed)
      : scenario_(scenario), v_(v), movers_(std::move(movers)), random_(seed),
        lidar_random_(seed ^ 0x9e3779b97f4a7c15ULL),  // its own stream: the radars' data do not change with it
        frame_(*LocalEnuConverter::Create(scenario.origin)) {
    errors_.wheel_scale = 1.0 + 0.005 * random_.Normal(1.0);
    errors_.yaw_rate_bias_radps = 0.002 * random_.Normal(1.0);
    errors_.yaw_rate_gain = 1.0 + 0.01 * random_.Normal(1.0);
    for (const auto& m : v.vehicle.rig.radars) {
      reach_m_ = std::max(reach_m_, m.max_range_m + m.T_vehicle_sensor_2d().translation().norm());
    }
    for (const auto& m : v.vehicle.rig.point_clouds) {
      reach_m_ = std::max(reach_m_, m.max_range_m + m.T_vehicle_sensor.translation().norm());
    }
  }

  void Run(std::vector<std::pair<int64_t, SensorMessage>>* out, std::vector<StampedPose2d>* truth) {
    const int64_t end_ns = SecondsToNanos(scenario_.duration_s);
    // Each sensor runs at its own rate with its own phase.
    struct Stream {
      int64_t period_ns;
      int64_t next_ns;
      int radar;  // -1 wheel, -2 imu, -3 gnss, -4 truth, <= kCloudStream: point-cloud sensor kCloudStream - i
    };
    std::vector<Stream> streams = {{20'000'000, 0, -1}, {10'000'000, 3'000'000, -2}, {10'000'000, 0, -4}};
    if (scenario_.gnss && v_.gnss) streams.push_back({1'000'000'000, 500'000'000, -3});
    for (std::size_t i = 0; i < v_.vehicle.rig.radars.size(); ++i) {
      const auto& m = v_.vehicle.rig.radars[i];
      streams.push_back({SecondsToNanos(m.cycle_time_s), SecondsToNanos(0.011 * static_cast<double>(i)), static_cast<int>(i)});
    }
    for (std::size_t i = 0; i < v_.vehicle.rig.point_clouds.size(); ++i) {
      streams.push_back({SecondsToNanos(lidar_.period_s), SecondsToNanos(0.007 + 0.005 * static_cast<double>(i)),
                         kCloudStream - static_cast<int>(i)});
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
        case -1: m.payload = MakeWheelSpeed(t); break;
        case -2: m.payload = MakeImu(t); break;
        case -3:
          if (InDropout(NanosToSeconds(t))) continue;
          m.payload = MakeGnss(t);
          break;
        case -4: truth->push_back({kStartNs + t, PoseAt(t).T_world_vehicle}); continue;
        default:
          if (it->radar <= kCloudStream) {
            m.payload = MakeCloud(t, v_.vehicle.rig.point_clouds[static_cast<std::size_t>(kCloudStream - it->radar)]);
          } else {
            m.payload = MakeScan(t, v_.vehicle.rig.radars[static_cast<std::size_t>(it->radar)]);
          }
          break;
      }
      out->emplace_back(m.stamp_ns, std::move(m));
    }
  }

 private:
  PathPoint PoseAt(int64_t t_ns) const { return v_.At(NanosToSeconds(t_ns)); }
  double SpeedAt(int64_t t_ns) const { return v_.SpeedAt(NanosToSeconds(t_ns)); }
  bool InDropout(double t_s) const {
    for (const auto& [a, b] : scenario_.gnss_dropouts_s) {
      if (t_s >= a && t_s < b) return true;
    }
    return false;
  }

  WheelSpeed MakeWheelSpeed(int64_t t) {
    const double v = SpeedAt(t);
    // A standing wheel reads zero; a turning one has scale error and noise.
    return WheelSpeed{v < 0.01 ? 0.0 : std::max(0.0, v * errors_.wheel_scale + random_.Normal(0.02))};
  }

  Imu MakeImu(int64_t t) {
    const PathPoint p = PoseAt(t);
    const double v = SpeedAt(t);
    const double yaw_rate = v * p.curvature_1pm;
    Imu imu;
    imu.angular_velocity_radps.z() = yaw_rate * errors_.yaw_rate_gain + errors_.yaw_rate_bias_radps + random_.Normal(0.003);
    // One draw per statement (the order of a call's arguments is unspecified; this is gcc's).
    const double up_mps2 = 9.81 + random_.Normal(0.05);
    const double lateral_mps2 = v * yaw_rate + random_.Normal(0.05);
    const double forward_mps2 = v_.AccelerationAt(NanosToSeconds(t)) + random_.Normal(0.05);
    imu.linear_acceleration_mps2 = Eigen::Vector3d(forward_mps2, lateral_mps2, up_mps2);
    return imu;
  }

  GnssFix MakeGnss(int64_t t) {
    const Rigid2d T = PoseAt(t).T_world_vehicle;
    const Eigen::Vector2d antenna = T * v_.vehicle.rig.gnss_antenna_vehicle_m.head<2>();
    const double up_m = random_.Normal(3.0);  // one draw per statement, in gcc's order (see MakeImu)
    const double north_m = antenna.y() + random_.Normal(1.5);
    const double east_m = antenna.x() + random_.Normal(1.5);
    const GeodeticPoint g = frame_.FromEnu(Eigen::Vector3d(east_m, north_m, up_m));
    return GnssFix{g.latitude_deg, g.longitude_deg, g.altitude_m, 1.5, 3.0, GnssFixType::kSingle};
  }

  // The static objects within reach of the rig, re-cut when the vehicle has moved on.
  const World& NearWorld(const Eigen::Vector2d& position) {
    constexpr double kRecutM = 20.0;
    if (!near_valid_ || (position - near_center_).norm() > kRecutM) {
      near_world_ = scenario_.world.Near(position, reach_m_ + kRecutM);
      near_center_ = position;
      near_valid_ = true;
    }
    return near_world_;
  }

  RadarScan MakeScan(int64_t t, const RadarMount& mount) {
    const double t_s = NanosToSeconds(t);
    const PathPoint p = PoseAt(t);
    const double v = SpeedAt(t);
    const Rigid2d T_world_sensor = p.T_world_vehicle * mount.T_vehicle_sensor_2d();
    // Sensor velocity from the rigid-body relation v_P = v_O + w x r_P (seed 003 eqs. 3.13-3.15).
    const double w = v * p.curvature_1pm;
    const Eigen::Vector2d r = mount.T_vehicle_sensor_2d().translation();
    const Eigen::Vector2d v_vehicle(v - w * r.y(), w * r.x());
    const Eigen::Vector2d v_sensor_world = p.T_world_vehicle.rotation() * v_vehicle;

    const World& near = NearWorld(p.T_world_vehicle.translation());
    const World in_range = near.Near(T_world_sensor.translation(), mount.max_range_m);
    RadarView view;
    view.world = &in_range;
    for (const Mover& m : movers_) {
      MovingBox box = BoxAt(m, t_s);
      const double reach = mount.max_range_m + m.length_m + std::abs(m.center_offset_m);
      if ((box.corners_m[0] - T_world_sensor.translation()).norm() <= reach) view.movers.push_back(box);
    }
    return SimulateRadarScan(mount, T_world_sensor, v_sensor_world, view, &random_);
  }

  PointCloud MakeCloud(int64_t t, const PointCloudMount& mount) {
    const double t_s = NanosToSeconds(t);
    const PathPoint p = PoseAt(t);
    const World& near = NearWorld(p.T_world_vehicle.translation());
    const World in_range = near.Near(p.T_world_vehicle.translation(), mount.max_range_m + mount.T_vehicle_sensor.translation().norm());
    std::vector<MovingBox> boxes;
    for (const Mover& m : movers_) {
      MovingBox box = BoxAt(m, t_s);
      if ((box.corners_m[0] - p.T_world_vehicle.translation()).norm() <= mount.max_range_m + m.length_m + 5.0) {
        boxes.push_back(box);
      }
    }
    return SimulateLidarSweep(mount, lidar_, p.T_world_vehicle, in_range, boxes, &lidar_random_);
  }

  static constexpr int kCloudStream = -100;
  const Scenario& scenario_;
  const SimVehicle& v_;
  const std::vector<Mover> movers_;  // the scenario's road users and the other simulated vehicles
  Random random_;
  Random lidar_random_;
  LidarModel lidar_;
  LocalEnuConverter frame_;  // scenario origins are valid by construction
  OdometryErrors errors_;
  double reach_m_ = 0.0;
  World near_world_;
  Eigen::Vector2d near_center_ = Eigen::Vector2d::Zero();
  bool near_valid_ = false;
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
    // Each vehicle's radars see the scenario's road users and the other vehicles.
    std::vector<Mover> movers = scenario.movers;
    for (std::size_t j = 0; j < scenario.vehicles.size(); ++j) {
      if (j != i) movers.push_back(AsMover(scenario.vehicles[j]));
    }
    std::vector<std::pair<int64_t, SensorMessage>> messages;
    VehicleSimulator sim(scenario, v, std::move(movers), seed * 7919 + i);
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
  const int n_steps = static_cast<int>(std::floor(scenario.duration_s * 10.0 + 1e-9));
  for (const Mover& m : scenario.movers) {
    MoverTrack track{m.kind, m.length_m, m.width_m, {}, {}, m.center_offset_m};
    for (int k = 0; k <= n_steps; ++k) {
      const double t = 0.1 * k;
      track.poses.push_back({kStartNs + int64_t{100'000'000} * k, m.At(t).T_world_vehicle});
      track.speeds_mps.push_back(m.SpeedAt(t));
    }
    out.mover_tracks.push_back(track.poses);
    out.movers.push_back(std::move(track));
  }
  return out;
}

}  // namespace fleetslam::sim
