// A rectangular, axis-aligned picture of a ProbabilityGrid at the grid's resolution or a coarser one:
// what map queries and exports return.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/mapping/probability_grid.h"

namespace fleetslam {

inline constexpr uint8_t kUnknownCell = 255;

struct WorldRegion {
  double min_x_m = 0.0, min_y_m = 0.0, max_x_m = 0.0, max_y_m = 0.0;
};

struct GridRaster {
  double resolution_m = 0.0;
  double origin_x_m = 0.0;  // lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  uint32_t width = 0;
  uint32_t height = 0;
  // Row-major, row 0 at the bottom (min y). 0..100 = occupancy probability in percent, kUnknownCell = unknown.
  std::vector<uint8_t> cells;

  uint8_t at(uint32_t col, uint32_t row) const { return cells[static_cast<std::size_t>(row) * width + col]; }
};

struct RasterLimits {
  std::size_t max_cells = std::size_t{64} * 1024 * 1024;

  bool IsValid(std::string* error) const;
};

// Rasterises `region` (or everything known when nullopt) at `resolution_m` (0 = native). A coarser resolution
// must be an integer multiple of the native one (within 1e-6); each output cell takes the highest probability
// of the known cells it covers. Errors: INVALID_ARGUMENT for a bad region or resolution, RESOURCE_EXHAUSTED
// above the cell limit, FAILED_PRECONDITION when the grid is empty and no region is given.
StatusOr<GridRaster> Rasterize(const ProbabilityGrid& grid, const std::optional<WorldRegion>& region,
                               double resolution_m, const RasterLimits& limits);

}  // namespace fleetslam
