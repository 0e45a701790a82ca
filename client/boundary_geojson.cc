#include "client/boundary_geojson.h"

namespace fleetslam {

StatusOr<nlohmann::json> BoundariesGeoJson(const std::vector<BoundaryLine>& lines, const GeodeticPoint& origin) {
  auto enu = LocalEnuConverter::Create(origin);
  if (!enu.ok()) return enu.status();
  nlohmann::json features = nlohmann::json::array();
  for (const auto& l : lines) {
    nlohmann::json coords = nlohmann::json::array(), world = nlohmann::json::array();
    for (const auto& p : l.points_world) {
      const GeodeticPoint g = enu->FromEnu({p.x(), p.y(), 0.0});  // on the origin's tangent plane
      coords.push_back({g.longitude_deg, g.latitude_deg});
      world.push_back({p.x(), p.y()});
    }
    nlohmann::json props = {{"id", l.id},
                            {"mass_boundary", l.mass_boundary},
                            {"mass_not_boundary", l.mass_not_boundary},
                            {"mass_unknown", l.mass_unknown},
                            {"points_world_m", world}};
    if (!l.side.empty()) {
      props["side"] = l.side;
      props["lateral_distance_m"] = l.lateral_distance_m;
    }
    if (!l.segment_confidence.empty()) props["segment_confidence"] = l.segment_confidence;
    if (!l.vehicles.empty()) props["vehicles"] = l.vehicles;
    features.push_back({{"type", "Feature"}, {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}, {"properties", props}});
  }
  return nlohmann::json{{"type", "FeatureCollection"}, {"features", features}};
}

}  // namespace fleetslam
