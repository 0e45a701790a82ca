#include "core/security/authorization.h"

#include <algorithm>

namespace fleetslam {
namespace {

bool IsVehicleAction(Action a) {
  return a == Action::kRegisterVehicle || a == Action::kIngest || a == Action::kGetPose ||
         a == Action::kGetTrajectory || a == Action::kGetDynamicObjects || a == Action::kGetMergedView ||
         a == Action::kGetVehicleBoundaries || a == Action::kGetLiveMap;
}

// Read-only queries of one vehicle (by its map for a viewer).
bool IsVehicleQuery(Action a) { return IsVehicleAction(a) && a != Action::kRegisterVehicle && a != Action::kIngest; }

bool IsMapQuery(Action a) {
  return a == Action::kListVehicles || a == Action::kGetMap || a == Action::kGetMapBoundaries ||
         a == Action::kExportOctoMap || a == Action::kExportPoseGraph;
}

Status Denied(const Principal& p, Action a, const std::string& why) {
  return PermissionDenied(std::string(RoleName(p.role)) + " " + Describe(p) + " may not call " + ActionName(a) +
                          (why.empty() ? std::string() : ": " + why));
}

}  // namespace

const char* ActionName(Action action) {
  switch (action) {
    case Action::kRegisterVehicle: return "RegisterVehicle";
    case Action::kIngest: return "Ingest";
    case Action::kListVehicles: return "ListVehicles";
    case Action::kGetStatus: return "GetStatus";
    case Action::kSubscribe: return "Subscribe";
    case Action::kGetPose: return "GetPose";
    case Action::kGetTrajectory: return "GetTrajectory";
    case Action::kGetDynamicObjects: return "GetDynamicObjects";
    case Action::kGetMergedView: return "GetMergedView";
    case Action::kGetVehicleBoundaries: return "GetRoadBoundaries of a vehicle";
    case Action::kGetMap: return "GetMap";
    case Action::kGetLiveMap: return "GetMap of a vehicle's live grid";
    case Action::kGetMapBoundaries: return "GetRoadBoundaries of a map";
    case Action::kExportOctoMap: return "ExportOctoMap";
    case Action::kExportPoseGraph: return "ExportPoseGraph";
    case Action::kFinishTrajectory: return "FinishTrajectory";
    case Action::kRunFinalOptimization: return "RunFinalOptimization";
    case Action::kSaveState: return "SaveState";
    case Action::kLoadState: return "LoadState";
  }
  return "an unknown action";
}

bool VehicleInScope(const Principal& principal, const std::string& vehicle_id) {
  return !vehicle_id.empty() && std::any_of(principal.scope.begin(), principal.scope.end(), [&](const std::string& p) {
    return !p.empty() && vehicle_id.compare(0, p.size(), p) == 0;
  });
}

bool MapInScope(const Principal& principal, const std::string& map_id) {
  return std::any_of(principal.scope.begin(), principal.scope.end(),
                     [&](const std::string& m) { return m == kAllMaps || (!map_id.empty() && m == map_id); });
}

Status Authorize(const Principal& principal, Action action, const AccessTarget& target) {
  switch (principal.role) {
    case Role::kOperator: return Status::Ok();
    case Role::kVehicle:
      if (!IsVehicleAction(action)) return Denied(principal, action, "a vehicle streams and reads only its own data");
      if (!VehicleInScope(principal, target.vehicle_id)) {
        return Denied(principal, action, "vehicle \"" + target.vehicle_id + "\" is outside its scope");
      }
      return Status::Ok();
    case Role::kViewer: {
      const bool all_maps = MapInScope(principal, "");
      if (action == Action::kGetStatus || action == Action::kSubscribe) {
        if (all_maps) return Status::Ok();
        return Denied(principal, action, "it spans every map, and the viewer's scope is not \"*\"");
      }
      if (IsMapQuery(action)) {
        if (MapInScope(principal, target.map_id)) return Status::Ok();
        if (target.map_id.empty()) return Denied(principal, action, "name a map of its scope");
        return Denied(principal, action, "map \"" + target.map_id + "\" is outside its scope");
      }
      if (IsVehicleQuery(action)) {
        if (all_maps) return Status::Ok();
        const std::string map_id = target.map_of_vehicle ? target.map_of_vehicle(target.vehicle_id) : std::string();
        if (!map_id.empty() && MapInScope(principal, map_id)) return Status::Ok();
        return Denied(principal, action, "vehicle \"" + target.vehicle_id + "\" is not in a map of its scope");
      }
      return Denied(principal, action, "a viewer only queries");
    }
  }
  return Denied(principal, action, "unknown role");
}

}  // namespace fleetslam
