// A GetRoadBoundaries answer's lines as BoundaryLine (client/boundary_geojson.h), for the CLI's GeoJSON and the
// web map's GET /api/boundaries.geojson.
#pragma once

#include "client/boundary_geojson.h"
#include "fleetslam/v1/map.pb.h"

namespace fleetslam {

BoundaryLine ToBoundaryLine(const v1::RoadBoundary& boundary);

}  // namespace fleetslam
