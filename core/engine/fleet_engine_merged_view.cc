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

// The ego's map's other vehicles, each as SourceOf says.
std::vector<MergedViewSource> OthersOf(const VehicleRegistry& registry, const VehicleSession& ego) {
  std::vector<MergedViewSource> others;
  for (const auto& s : registry.Sessions(ego.vehicle().map_id)) {
    if (s->id() != ego.id()) others.push_back(SourceOf(*s));
  }
  return others;
}

// The warnings of a view with the objects they name (renumbered), without the rest of the view.
WarningAssessment AssessmentOf(MergedView view) {
  WarningAssessment a;
  for (CollisionWarning& w : view.warnings) {
    a.objects.push_back(std::move(view.objects[w.object_index]));
    w.object_index = a.objects.size() - 1;
    a.warnings.push_back(std::move(w));
  }
  return a;
}

}  // namespace

StatusOr<MergedView> FleetEngine::GetMergedView(const std::string& ego_vehicle_id, double radius_m) const {
  FLEETSLAM_ASSIGN_OR_RETURN(const auto ego, FindSession(ego_vehicle_id));
  FLEETSLAM_RETURN_IF_ERROR(CheckMergedViewRadius(radius_m, options_.merged_view));  // before copying anything
  FLEETSLAM_ASSIGN_OR_RETURN(MergedView view, BuildMergedView(SourceOf(*ego), OthersOf(registry_, *ego), radius_m,
                                                              options_.merged_view, options_.live_grid));
  view.map_id = ego->vehicle().map_id;
  return view;
}

StatusOr<WarningEvent> FleetEngine::AssessWarnings(const std::string& ego_vehicle_id) const {
  FLEETSLAM_ASSIGN_OR_RETURN(const auto ego, FindSession(ego_vehicle_id));
  const MergedViewOptions& o = options_.merged_view;
  const MergedViewSource ego_source = SourceOf(*ego);
  FLEETSLAM_ASSIGN_OR_RETURN(MergedView fleet, BuildMergedView(ego_source, OthersOf(registry_, *ego), o.warning_radius_m,
                                                               o, options_.live_grid, MergedViewGrid::kNone));
  FLEETSLAM_ASSIGN_OR_RETURN(MergedView alone,
                             BuildMergedView(ego_source, {}, o.warning_radius_m, o, options_.live_grid, MergedViewGrid::kNone));
  WarningEvent event;
  event.ego_vehicle_id = ego_vehicle_id;
  event.map_id = ego->vehicle().map_id;
  event.stamp_ns = fleet.stamp_ns;
  event.cooperative = AssessmentOf(std::move(fleet));
  event.own_sensors = AssessmentOf(std::move(alone));
  return event;
}

void FleetEngine::AddWarnings(const VehicleSession& session, EngineEvents* events) const {
  if (!events->pose || options_.merged_view.warning_interval_s <= 0.0 || !listeners_.WantsWarnings()) return;
  if (session.restored() || session.merge_status().frame != "map") return;
  if (!warning_monitor_.Due(session.id(), events->pose->pose.stamp_ns)) return;
  auto event = AssessWarnings(session.id());
  if (!event.ok()) return;  // no pose yet
  warning_monitor_.MarkChange(&*event);
  events->warnings = std::move(*event);
}

}  // namespace fleetslam
