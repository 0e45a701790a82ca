// The merged view's grid (merged_view.h): several vehicles' live grids resampled into the ego's vehicle frame
// and fused by summing their log-odds (independent observations, seed 003 eq. 4.4), clamped.
#pragma once

#include <vector>

#include "core/mapping/grid_raster.h"
#include "core/mapping/live_grid.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

// One live grid and where its frame is in the world.
struct PlacedLiveGrid {
  const LiveGridWindow* window = nullptr;  // not owned
  Rigid2d T_world_grid;
};

// The square [-radius_m, radius_m]^2 of the frame T_world_ego, ceil(2 radius / resolution) cells a side at
// `options.resolution_m`, centred on the ego (origin = -side / 2). Each cell takes, from every grid, the cell its
// centre falls in (nearest); the sum of the known ones (|l| >= 0.05) is clamped to [min_log_odds, max_log_odds]
// and written as a probability in percent; a cell no grid knows is kUnknownCell.
GridRaster FuseLiveGrids(const std::vector<PlacedLiveGrid>& grids, const Rigid2d& T_world_ego, double radius_m,
                         const LiveGridOptions& options);

}  // namespace fleetslam
