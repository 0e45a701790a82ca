#include "core/engine/trajectory_builder.h"

#include <algorithm>
#include <type_traits>

namespace fleetslam {

TrajectoryBuilder::TrajectoryBuilder(const VehicleDescription& vehicle) : vehicle_(vehicle) {}

std::vector<Ray> TrajectoryBuilder::AddMessage(const SensorMessage& message) {
  latest_stamp_ns_ = std::max(latest_stamp_ns_, message.stamp_ns);
  return std::visit(
      [&](const auto& payload) -> std::vector<Ray> {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, RadarScan>) {
          return AddRadarScan(message.stamp_ns, payload);
        } else if constexpr (std::is_same_v<T, WheelSpeed>) {
          ++counters_.wheel_speeds;
          dead_reckoning_.AddWheelSpeed(message.stamp_ns, payload.speed_mps);
        } else if constexpr (std::is_same_v<T, Imu>) {
          ++counters_.imus;
          dead_reckoning_.AddYawRate(message.stamp_ns, payload.angular_velocity_radps.z());
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          ++counters_.gnss_fixes;
        } else {
          ++counters_.point_clouds;
        }
        return {};
      },
      message.payload);
}

std::vector<Ray> TrajectoryBuilder::AddRadarScan(int64_t stamp_ns, const RadarScan& scan) {
  const RadarMount* mount = vehicle_.rig.FindRadar(scan.sensor_id);
  if (mount == nullptr) return {};  // validation guarantees a mount; nothing to do otherwise
  ++counters_.scans;
  const Rigid2d T_world_vehicle = dead_reckoning_.PoseAt(stamp_ns);
  trajectory_.push_back({stamp_ns, T_world_vehicle});
  const Rigid2d T_world_sensor = T_world_vehicle * mount->T_vehicle_sensor_2d();
  std::vector<Ray> rays;
  rays.reserve(scan.detections.size());
  for (const auto& d : scan.detections) {
    Ray ray;
    ray.origin_world_m = T_world_sensor.translation();
    ray.hit_world_m = T_world_sensor * d.PointInSensorPlane();
    ray.range_sigma_m = d.range_rms_m > 0.0 ? d.range_rms_m : mount->range_rms_m;
    rays.push_back(ray);
  }
  counters_.detections_inserted += rays.size();
  return rays;
}

StampedPose2d TrajectoryBuilder::CurrentPose() const {
  return {latest_stamp_ns_, dead_reckoning_.PoseAt(latest_stamp_ns_)};
}

}  // namespace fleetslam
