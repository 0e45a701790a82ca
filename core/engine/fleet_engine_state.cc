// FleetEngine::CaptureState and RestoreState (engine_state.h).
#include <set>

#include "core/engine/engine_state.h"
#include "core/engine/fleet_engine.h"
#include "core/engine/vehicle_session.h"

namespace fleetslam {

EngineState FleetEngine::CaptureState() const { return Capture(""); }

StatusOr<EngineState> FleetEngine::CaptureMapState(const std::string& map_id) const {
  FLEETSLAM_RETURN_IF_ERROR(FindMap(map_id).status());
  return Capture(map_id);
}

EngineState FleetEngine::Capture(const std::string& only_map_id) const {
  const auto sessions = registry_.Sessions(only_map_id);
  const auto maps = registry_.Maps();
  EngineState state;
  std::map<std::string, std::pair<std::vector<WorldSubmap>, std::vector<WorldNodeRays>>> shares;  // by vehicle
  for (const auto& m : maps) {
    if (!only_map_id.empty() && m->map_id() != only_map_id) continue;
    FleetMap::Capture capture = m->CaptureState();
    for (auto& [vehicle_id, share] : capture.shares) shares[vehicle_id] = std::move(share);
    state.maps.push_back(std::move(capture.map));
  }
  for (const auto& s : sessions) {
    SavedVehicle saved = s->Capture();
    if (const auto share = shares.find(s->id()); share != shares.end()) {
      saved.submaps = std::move(share->second.first);
      saved.recent_nodes = std::move(share->second.second);
    }
    state.vehicles.push_back(std::move(saved));
  }
  return state;
}

Status FleetEngine::RestoreState(EngineState state) {
  // Everything is checked and built first, then added to the registry in one step.
  std::set<std::string> map_ids;
  std::map<std::string, std::shared_ptr<FleetMap>> maps;
  for (SavedMap& saved : state.maps) {
    if (!map_ids.insert(saved.map_id).second) return InvalidArgument("map \"" + saved.map_id + "\" is in the state twice");
    FLEETSLAM_ASSIGN_OR_RETURN(std::shared_ptr<FleetMap> m, FleetMap::FromSaved(std::move(saved), options_));
    maps[m->map_id()] = std::move(m);
  }
  std::map<std::string, std::shared_ptr<VehicleSession>> sessions;
  std::set<std::string> maps_with_shares;
  for (SavedVehicle& saved : state.vehicles) {
    const std::string where = "vehicle \"" + saved.vehicle.vehicle_id + "\"";
    FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(saved.vehicle).WithContext(where));
    if (sessions.count(saved.vehicle.vehicle_id) > 0) return InvalidArgument(where + " is in the state twice");
    const auto m = maps.find(saved.vehicle.map_id);
    if (m == maps.end()) return InvalidArgument(where + ": its map \"" + saved.vehicle.map_id + "\" is not in the state");
    for (const WorldSubmap& w : saved.submaps) {
      if (!w.submap) return InvalidArgument(where + ": a submap without a grid");
    }
    for (const WorldNodeRays& n : saved.recent_nodes) {
      if (!n.rays_node) return InvalidArgument(where + ": node " + std::to_string(n.index) + " without rays");
    }
    auto builder = TrajectoryBuilder::Create(saved.vehicle, options_.trajectory, m->second->origin(), options_.insertion);
    if (!builder.ok()) return builder.status().WithContext(where);
    if (!saved.submaps.empty() || !saved.recent_nodes.empty()) {
      m->second->AddFrozenShare(saved.vehicle.vehicle_id, VehicleMapPart::Frozen(saved.submaps, saved.recent_nodes));
      maps_with_shares.insert(m->first);
    }
    const VehicleDescription vehicle = saved.vehicle;
    const SessionCounters counters = saved.counters;
    sessions[vehicle.vehicle_id] = std::make_shared<VehicleSession>(
        vehicle, m->second, std::move(*builder), options_,
        static_cast<TrajectoryRecord&&>(saved),  // moves only the record part of `saved`
        counters);
  }
  EngineEvents events;
  for (const std::string& id : maps_with_shares) events.maps.push_back(maps[id]->Rebuild());  // not yet shared
  FLEETSLAM_RETURN_IF_ERROR(registry_.AddRestored(maps, sessions));
  listeners_.Dispatch(events);
  return Status::Ok();
}

}  // namespace fleetslam
