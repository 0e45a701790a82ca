#include "core/engine/vehicle_registry.h"

namespace fleetslam {

bool SameDescription(const VehicleDescription& a, const VehicleDescription& b) {
  if (a.vehicle_id != b.vehicle_id || a.fleet_id != b.fleet_id || a.map_id != b.map_id || a.mode != b.mode) return false;
  if (a.rig.radars.size() != b.rig.radars.size() || a.rig.point_clouds.size() != b.rig.point_clouds.size()) return false;
  if (!a.rig.gnss_antenna_vehicle_m.isApprox(b.rig.gnss_antenna_vehicle_m)) return false;
  for (std::size_t i = 0; i < a.rig.radars.size(); ++i) {
    const auto &x = a.rig.radars[i], &y = b.rig.radars[i];
    if (x.sensor_id != y.sensor_id || x.model != y.model || !x.T_vehicle_sensor.isApprox(y.T_vehicle_sensor) ||
        x.azimuth_fov_rad != y.azimuth_fov_rad || x.elevation_fov_rad != y.elevation_fov_rad ||
        x.min_range_m != y.min_range_m || x.max_range_m != y.max_range_m || x.cycle_time_s != y.cycle_time_s ||
        x.range_rms_m != y.range_rms_m || x.azimuth_rms_rad != y.azimuth_rms_rad ||
        x.range_rate_rms_mps != y.range_rate_rms_mps) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.rig.point_clouds.size(); ++i) {
    const auto &x = a.rig.point_clouds[i], &y = b.rig.point_clouds[i];
    if (x.sensor_id != y.sensor_id || !x.T_vehicle_sensor.isApprox(y.T_vehicle_sensor) ||
        x.max_range_m != y.max_range_m || x.synthetic_scan != y.synthetic_scan) {
      return false;
    }
  }
  return true;
}

std::shared_ptr<VehicleSession> VehicleRegistry::Find(const std::string& vehicle_id) const {
  MutexLock lock(&mu_);
  const auto it = sessions_.find(vehicle_id);
  return it == sessions_.end() ? nullptr : it->second;
}

std::shared_ptr<FleetMap> VehicleRegistry::FindMap(const std::string& map_id) const {
  MutexLock lock(&mu_);
  const auto it = maps_.find(map_id);
  return it == maps_.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<VehicleSession>> VehicleRegistry::Sessions(const std::string& map_id) const {
  MutexLock lock(&mu_);
  std::vector<std::shared_ptr<VehicleSession>> out;
  for (const auto& [id, s] : sessions_) {
    if (map_id.empty() || s->vehicle().map_id == map_id) out.push_back(s);
  }
  return out;
}

std::vector<std::shared_ptr<FleetMap>> VehicleRegistry::Maps() const {
  MutexLock lock(&mu_);
  std::vector<std::shared_ptr<FleetMap>> out;
  for (const auto& [id, m] : maps_) out.push_back(m);
  return out;
}

StatusOr<RegisterOutcome> VehicleRegistry::Register(const VehicleDescription& vehicle,
                                                    const GeodeticOrigin& origin_if_new, const SessionFactory& make) {
  MutexLock lock(&mu_);
  if (shutting_down_) return Unavailable("the server is shutting down");
  if (const auto it = sessions_.find(vehicle.vehicle_id); it != sessions_.end()) {
    if (!SameDescription(it->second->vehicle(), vehicle)) {
      return AlreadyExists("vehicle \"" + vehicle.vehicle_id +
                           "\" is already registered with a different rig or map; register it under a new id");
    }
    return RegisterOutcome{false, it->second->queue().counters().last_accepted_seq};
  }
  if (sessions_.size() >= options_.max_vehicles) {
    return ResourceExhausted("engine.limits.max_vehicles: this server already holds " +
                             std::to_string(options_.max_vehicles) + " vehicles; vehicle \"" + vehicle.vehicle_id +
                             "\" is not registered");
  }
  const auto existing = maps_.find(vehicle.map_id);
  if (existing == maps_.end() && maps_.size() >= options_.max_maps) {
    return ResourceExhausted("engine.limits.max_maps: this server already holds " + std::to_string(options_.max_maps) +
                             " maps; map \"" + vehicle.map_id + "\" is not created");
  }
  std::shared_ptr<FleetMap> map = existing != maps_.end()
                                      ? existing->second
                                      : std::make_shared<FleetMap>(vehicle.map_id, origin_if_new, options_);
  auto session = make(map);
  if (!session.ok()) return session.status();
  maps_[vehicle.map_id] = std::move(map);
  sessions_[vehicle.vehicle_id] = std::move(*session);
  return RegisterOutcome{true, 0};
}

Status VehicleRegistry::AddRestored(const std::map<std::string, std::shared_ptr<FleetMap>>& maps,
                                    const std::map<std::string, std::shared_ptr<VehicleSession>>& sessions) {
  MutexLock lock(&mu_);
  if (shutting_down_) return Unavailable("the server is shutting down");
  for (const auto& [id, m] : maps) {
    if (maps_.count(id) > 0) {
      return AlreadyExists("map \"" + id + "\" already exists on this server: a saved state adds maps, it does not "
                           "merge into existing ones");
    }
  }
  for (const auto& [id, s] : sessions) {
    if (sessions_.count(id) > 0) return AlreadyExists("vehicle \"" + id + "\" is already registered on this server");
  }
  maps_.insert(maps.begin(), maps.end());
  sessions_.insert(sessions.begin(), sessions.end());
  return Status::Ok();
}

void VehicleRegistry::BeginShutdown() {
  MutexLock lock(&mu_);
  shutting_down_ = true;
}

bool VehicleRegistry::shutting_down() const {
  MutexLock lock(&mu_);
  return shutting_down_;
}

}  // namespace fleetslam
