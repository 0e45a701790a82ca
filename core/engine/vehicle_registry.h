// The engine's vehicles and maps by id, and whether the engine is shutting down. Sessions and maps are
// shared: a caller keeps what it found alive while it works with it, without holding the registry's lock.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/engine/engine_options.h"
#include "core/engine/engine_types.h"
#include "core/engine/fleet_map.h"
#include "core/engine/vehicle_session.h"

namespace fleetslam {

class VehicleRegistry {
 public:
  explicit VehicleRegistry(const EngineOptions& options) : options_(options) {}
  VehicleRegistry(const VehicleRegistry&) = delete;
  VehicleRegistry& operator=(const VehicleRegistry&) = delete;

  std::shared_ptr<VehicleSession> Find(const std::string& vehicle_id) const FLEETSLAM_EXCLUDES(mu_);
  std::shared_ptr<FleetMap> FindMap(const std::string& map_id) const FLEETSLAM_EXCLUDES(mu_);
  // In vehicle-id order; every vehicle when `map_id` is empty.
  std::vector<std::shared_ptr<VehicleSession>> Sessions(const std::string& map_id = "") const FLEETSLAM_EXCLUDES(mu_);
  std::vector<std::shared_ptr<FleetMap>> Maps() const FLEETSLAM_EXCLUDES(mu_);

  // Makes a session for an unregistered vehicle: given the origin of its map (the existing map's, or the new
  // one's), it returns the session to add, built on the map `Register` passes.
  using SessionFactory = std::function<StatusOr<std::shared_ptr<VehicleSession>>(std::shared_ptr<FleetMap> map)>;
  // Registers `vehicle`, idempotently: an id already registered with the same description answers its last
  // accepted seq (and `make` is not called), with another one ALREADY_EXISTS. A new map is created with
  // `origin_if_new`. UNAVAILABLE while shutting down.
  StatusOr<RegisterOutcome> Register(const VehicleDescription& vehicle, const GeodeticOrigin& origin_if_new,
                                     const SessionFactory& make) FLEETSLAM_EXCLUDES(mu_);
  // Adds restored maps and sessions, all or none: ALREADY_EXISTS when an id is taken.
  Status AddRestored(const std::map<std::string, std::shared_ptr<FleetMap>>& maps,
                     const std::map<std::string, std::shared_ptr<VehicleSession>>& sessions) FLEETSLAM_EXCLUDES(mu_);

  void BeginShutdown() FLEETSLAM_EXCLUDES(mu_);
  bool shutting_down() const FLEETSLAM_EXCLUDES(mu_);

 private:
  const EngineOptions& options_;  // the engine's
  mutable Mutex mu_;
  std::map<std::string, std::shared_ptr<VehicleSession>> sessions_ FLEETSLAM_GUARDED_BY(mu_);
  std::map<std::string, std::shared_ptr<FleetMap>> maps_ FLEETSLAM_GUARDED_BY(mu_);
  bool shutting_down_ FLEETSLAM_GUARDED_BY(mu_) = false;
};

// Whether two registrations describe the same vehicle (id, fleet, map, mode and rig).
bool SameDescription(const VehicleDescription& a, const VehicleDescription& b);

}  // namespace fleetslam
