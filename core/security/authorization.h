// The authorization decision (docs/security.md "Roles"): may principal P do action A on vehicle V / map M?
// Pure logic, no transport: the server (server/access_guard.h) authenticates the caller and asks here before
// anything of the call reaches the engine.
#pragma once

#include <functional>
#include <string>

#include "core/common/status.h"
#include "core/security/principal.h"

namespace fleetslam {

// One per RPC of fleetslam.v1.FleetSlam (GetRoadBoundaries split by what it is asked about).
enum class Action {
  kRegisterVehicle,
  kIngest,
  kListVehicles,
  kGetStatus,
  kSubscribe,
  kGetPose,
  kGetTrajectory,
  kGetDynamicObjects,
  kGetMergedView,
  kGetVehicleBoundaries,  // GetRoadBoundaries with vehicle_id
  kGetMap,
  kGetLiveMap,        // GetMap with MAP_LAYER_LIVE: a vehicle's live grid
  kGetMapBoundaries,  // GetRoadBoundaries with map_id
  kExportOctoMap,
  kExportPoseGraph,
  kFinishTrajectory,
  kRunFinalOptimization,
  kSaveState,
  kLoadState,
};

// The RPC's name ("SaveState"; "GetRoadBoundaries of a vehicle").
const char* ActionName(Action action);

// What the call is about. `vehicle_id` for the vehicle actions, `map_id` (resolved: never empty for a map
// action) for the map ones. `map_of_vehicle`: the map of `vehicle_id` ("" when unknown), asked only when a
// map-scoped viewer queries a vehicle.
struct AccessTarget {
  std::string vehicle_id;
  std::string map_id;
  std::function<std::string(const std::string& vehicle_id)> map_of_vehicle;
};

// OK, or PERMISSION_DENIED naming the principal, its role and the action (and the vehicle or map out of scope).
//   operator  everything
//   vehicle   RegisterVehicle, Ingest, GetPose, GetTrajectory, GetDynamicObjects, GetMergedView, GetRoadBoundaries
//             and GetMap's live layer of a vehicle: only for vehicle ids that start with one of its scope's prefixes
//   viewer    the queries (ListVehicles, GetPose, GetTrajectory, GetDynamicObjects, GetMergedView,
//             GetRoadBoundaries, GetMap, ExportOctoMap, ExportPoseGraph) of the maps in its scope; GetStatus and
//             Subscribe (which span every map) only with scope "*"
Status Authorize(const Principal& principal, Action action, const AccessTarget& target);

// True when `vehicle_id` starts with one of the vehicle principal's prefixes.
bool VehicleInScope(const Principal& principal, const std::string& vehicle_id);
// True when the viewer's scope holds `map_id` or "*".
bool MapInScope(const Principal& principal, const std::string& map_id);

}  // namespace fleetslam
