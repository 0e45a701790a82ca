// FleetEngine::GetMergedView (merged_view.h): each vehicle of the ego's map as its pipeline last published it
// (VehiclePipeline::Surroundings: no wait for a message being applied, the live grid's window shared, not
// copied), then the view built without any lock.
#include "core/engine/fleet_engine.h"
#include "core/engine/merged_view.h"
#include "core/engine/vehicle_session.h"

namespace fleetslam {
namespace {

MergedViewSource SourceOf(const VehicleSession& s) {
  MergedViewSource source;
  source.vehicle_id = s.id();
  source.frame = s.merge_status().frame;
  source.restored = s.restored().has_value();
  // A vehicle outside the map's frame is left out whatever it sees: its surroundings are not read.
  if (source.frame == "map" && !source.restored) source.surroundings = s.pipeline().Surroundings();
  return source;
}

}  // namespace

StatusOr<MergedView> FleetEngine::GetMergedView(const std::string& ego_vehicle_id, double radius_m) const {
  FLEETSLAM_ASSIGN_OR_RETURN(const auto ego, FindSession(ego_vehicle_id));
  FLEETSLAM_RETURN_IF_ERROR(CheckMergedViewRadius(radius_m, options_.merged_view));  // before copying anything
  std::vector<MergedViewSource> others;
  for (const auto& s : registry_.Sessions(ego->vehicle().map_id)) {
    if (s->id() != ego_vehicle_id) others.push_back(SourceOf(*s));
  }
  FLEETSLAM_ASSIGN_OR_RETURN(
      MergedView view, BuildMergedView(SourceOf(*ego), others, radius_m, options_.merged_view, options_.live_grid));
  view.map_id = ego->vehicle().map_id;
  return view;
}

}  // namespace fleetslam
