// Road boundaries as GeoJSON (RFC 7946): a FeatureCollection of LineStrings in WGS84 longitude / latitude
// (converted from the map's world frame through its geodetic origin), each with its world-frame vertices and
// evidence as properties. Written by `fleetslam run` (DIR/boundaries.geojson) and `fleetslam boundaries
// --format geojson`, so any GIS tool can draw them over a map.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/status.h"
#include "core/geo/local_enu.h"

namespace fleetslam {

// One boundary polyline, whichever query produced it.
struct BoundaryLine {
  uint64_t id = 0;
  std::string side;                          // "left", "right" or "" (fused map lines have no side)
  std::vector<Eigen::Vector2d> points_world;
  std::vector<double> segment_confidence;    // one per segment (may be empty)
  double mass_boundary = 0.0, mass_not_boundary = 0.0, mass_unknown = 1.0;
  double lateral_distance_m = 0.0;           // vehicle queries only
  std::vector<std::string> vehicles;         // who saw it (map queries)
};

// INVALID_ARGUMENT for an origin GeographicLib refuses.
StatusOr<nlohmann::json> BoundariesGeoJson(const std::vector<BoundaryLine>& lines, const GeodeticPoint& origin);

}  // namespace fleetslam
