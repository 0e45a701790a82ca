// FleetEngine::CaptureState and RestoreState (engine_state.h).
#include <set>

#include "core/engine/engine_state.h"
#include "core/engine/fleet_engine.h"
#include "core/engine/vehicle_session.h"

namespace fleetslam {

EngineState FleetEngine::CaptureState() const {
  std::vector<std::shared_ptr<VehicleSession>> sessions;
  std::vector<std::shared_ptr<MapState>> maps;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, s] : sessions_) sessions.push_back(s);
    for (const auto& [id, m] : maps_) maps.push_back(m);
  }
  EngineState state;
  std::map<std::string, std::pair<std::vector<WorldSubmap>, std::vector<WorldNodeRays>>> shares;  // by vehicle
  for (const auto& m : maps) {
    SavedMap saved;
    saved.map_id = m->map_id;
    saved.origin = m->origin;
    std::shared_lock<std::shared_mutex> lock(m->mutex);
    for (const auto& [vehicle_id, part] : m->parts) shares[vehicle_id] = {part.WorldSubmaps(), part.WorldRecentNodes()};
    if (m->parts.empty() && m->grid.tile_count() > 0) saved.grid = m->grid.Copy();
    saved.boundaries = m->boundaries.lines();
    saved.next_boundary_id = m->boundaries.next_id();
    if (m->octomap && !m->octomap->empty()) {
      saved.octomap_tree_data = m->octomap->WriteTreeData();
      saved.octomap_resolution_m = m->octomap->resolution_m();
    }
    state.maps.push_back(std::move(saved));
  }
  for (const auto& s : sessions) {
    SavedVehicle saved;
    saved.vehicle = s->vehicle;
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      saved.counters = s->counters;
      saved.finished = s->finished;
    }
    if (s->restored) {
      static_cast<TrajectoryRecord&>(saved) = *s->restored;
    } else {
      if (s->graph) {
        std::lock_guard<std::mutex> lock(s->graph_mutex);
        if (s->graph->started()) saved.pose_graph = s->graph->ToPoseGraphData();
      }
      std::lock_guard<std::mutex> lock(s->state_mutex);
      saved.trajectory = s->builder.trajectory();
      saved.optimized = s->builder.optimized();
      saved.scans_processed = s->builder.counters().scans;
      saved.detections_inserted = s->builder.counters().detections_inserted;
      saved.distance_travelled_m = s->builder.distance_travelled_m();
    }
    if (const auto share = shares.find(s->vehicle.vehicle_id); share != shares.end()) {
      saved.submaps = std::move(share->second.first);
      saved.recent_nodes = std::move(share->second.second);
    }
    state.vehicles.push_back(std::move(saved));
  }
  return state;
}

Status FleetEngine::RestoreState(EngineState state) {
  // Everything is checked and built first, then added under the engine's lock in one step.
  std::set<std::string> map_ids;
  std::map<std::string, std::shared_ptr<MapState>> maps;
  for (SavedMap& saved : state.maps) {
    const std::string where = "map \"" + saved.map_id + "\"";
    if (!map_ids.insert(saved.map_id).second) return InvalidArgument(where + " is in the state twice");
    auto m = std::make_shared<MapState>(saved.map_id, saved.origin, options_.grid, options_.boundary_map);
    if (saved.grid) {
      if (saved.grid->resolution_m() != options_.grid.resolution_m) {
        return FailedPrecondition(where + ": saved with grid.resolution_m " + std::to_string(saved.grid->resolution_m()) +
                                  ", this server uses " + std::to_string(options_.grid.resolution_m));
      }
      m->grid = saved.grid->Copy();
      m->base_grid = std::move(saved.grid);
    }
    m->boundaries.Restore(std::move(saved.boundaries), saved.next_boundary_id);
    if (options_.octomap_enabled) m->octomap = std::make_unique<OctoMap3d>(options_.octomap);
    if (!saved.octomap_tree_data.empty()) {
      if (!options_.octomap_enabled) {
        return FailedPrecondition(where + " has 3D data (OctoMap) and engine.octomap.enabled is false on this server");
      }
      if (saved.octomap_resolution_m != options_.octomap.resolution_m) {
        return FailedPrecondition(where + ": its OctoMap has resolution_m " + std::to_string(saved.octomap_resolution_m) +
                                  ", this server's engine.octomap.resolution_m is " +
                                  std::to_string(options_.octomap.resolution_m));
      }
      FLEETSLAM_RETURN_IF_ERROR(m->octomap->Restore(saved.octomap_tree_data).WithContext(where));
    }
    maps[saved.map_id] = std::move(m);
  }
  std::map<std::string, std::shared_ptr<VehicleSession>> sessions;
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
    auto builder = TrajectoryBuilder::Create(saved.vehicle, options_.trajectory, m->second->origin, options_.insertion);
    if (!builder.ok()) return builder.status().WithContext(where);
    auto session = std::make_shared<VehicleSession>(saved.vehicle, m->second, std::move(*builder), options_.live_grid,
                                                    options_.road_boundaries);
    session->finished = true;
    session->counters = saved.counters;
    session->restored = static_cast<TrajectoryRecord&&>(saved);  // moves only the record part of `saved`
    if (!saved.submaps.empty() || !saved.recent_nodes.empty()) {
      m->second->parts[saved.vehicle.vehicle_id] = VehicleMapPart::Frozen(saved.submaps, saved.recent_nodes);
    }
    sessions[saved.vehicle.vehicle_id] = std::move(session);
  }
  std::vector<MapEvent> events;
  for (const auto& [id, m] : maps) {
    if (!m->parts.empty()) events.push_back(RebuildGrid(*m));  // not yet shared: no lock needed
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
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
  }
  for (const MapEvent& e : events) Notify(e);
  return Status::Ok();
}

}  // namespace fleetslam
