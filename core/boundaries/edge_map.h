// The edge map of seed 000 Algorithm 2 (M_edge = Gradient(M_occu)) over the live grid around a vehicle.
// The gradient is the morphological one of the occupied set (occupancy probability >= occupied_probability):
// occupied cells with at least one 4-neighbour that is not occupied, i.e. the outline of what is occupied.
// A Sobel magnitude would peak beside a thin radar structure (a guardrail is one or two cells wide) and
// favour its free, ray-traced side, biasing every line towards the road by a cell; the outline of a thin
// structure is the structure itself, and of a building its facade.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/mapping/live_grid.h"

namespace fleetslam {

struct EdgeMapOptions {
  // Between 0.5 and one radar hit's peak (RayInsertionOptions::p_hit, 0.7): with the live grid's forgetting
  // (half-life 4 s) a lone hit, such as a clutter detection, is an edge for 1.8 s (4.3 s at 0.6), a structure
  // seen again for as long as it is seen. At 0.7 a structure seen at long range, a few hits per cell, fades.
  double occupied_probability = 0.65;

  bool IsValid(std::string* error) const;
};

// How long one lone radar hit stays an edge: eq. 6 forgetting (grid.half_life_s) from the hit's peak
// log-odds (grid.sensor.p_hit) down to edges.occupied_probability; 0 when the threshold is at or above the peak.
double LoneHitEdgeSeconds(const LiveGridOptions& grid, const EdgeMapOptions& edges);

// Centres (world frame) of the edge cells within `radius_m` of `centre_world_m`.
std::vector<Eigen::Vector2d> EdgePoints(const LiveGrid& grid, const Eigen::Vector2d& centre_world_m, double radius_m,
                                        const EdgeMapOptions& options);

}  // namespace fleetslam
