// Roads as the truth sees them (boundaries cut at junctions) and as the world builders use them (lines at
// an offset from a road's edge, for curbs, guardrails, posts and facades).
#pragma once

#include <functional>
#include <vector>

#include "core/eval/boundary_metrics.h"
#include "tools/sim/simulator.h"

namespace fleetslam::sim {

// A straight open road from `a_m` to `b_m`.
Road StraightRoad(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double width_m, std::string name = "");

// Every road's two edges sampled every `step_m`, cut where they run across another road's surface (a side
// road's mouth, a crossing, a roundabout entry): the true road boundaries. Side roads are expected to end at
// the edge of the road they join (not at its centreline).
std::vector<Polyline> RoadBoundaries(const std::vector<Road>& roads, double step_m);

// One boundary run of a road: the physical boundary (the edge moved out by the road's setback on that side)
// and the carriageway edge it runs along, cut at junctions exactly like RoadBoundaries (the same runs).
struct RoadBoundaryLine {
  Polyline physical;
  Polyline edge;
  std::size_t road = 0;
  int side = +1;  // +1 left, -1 right of the road's centreline direction
};
std::vector<RoadBoundaryLine> RoadBoundaryLines(const std::vector<Road>& roads, double step_m);

// The part of `roads[index]`'s edges that RoadBoundaries keeps, on one side (+1 left, -1 right), moved
// `outward_m` further out from the road (e.g. a guardrail 1 m beyond the edge).
std::vector<Polyline> RoadSideLines(const std::vector<Road>& roads, std::size_t index, int side, double outward_m,
                                    double step_m);

// A path as a polyline, sampled every `step_m` (both ends included).
Polyline SamplePath(const Path& path, double step_m);

// Calls `place(point, tangent)` every `spacing_m` along a polyline, starting `phase_m` in.
void PlaceAlong(const Polyline& line, double spacing_m, double phase_m,
                const std::function<void(const Eigen::Vector2d&, const Eigen::Vector2d&)>& place);

}  // namespace fleetslam::sim
