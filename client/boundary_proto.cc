#include "client/boundary_proto.h"

namespace fleetslam {

BoundaryLine ToBoundaryLine(const v1::RoadBoundary& b) {
  BoundaryLine l;
  l.id = b.track_id();
  l.side = b.side() == v1::BOUNDARY_SIDE_LEFT ? "left" : (b.side() == v1::BOUNDARY_SIDE_RIGHT ? "right" : "");
  for (const auto& p : b.points()) l.points_world.emplace_back(p.x_m(), p.y_m());
  l.segment_confidence.assign(b.segment_confidence().begin(), b.segment_confidence().end());
  l.mass_boundary = b.mass_boundary();
  l.mass_not_boundary = b.mass_not_boundary();
  l.mass_unknown = b.mass_unknown();
  l.lateral_distance_m = b.lateral_distance_m();
  l.vehicles.assign(b.vehicle_ids().begin(), b.vehicle_ids().end());
  return l;
}

}  // namespace fleetslam
