// The web map's tiles: tile (i, j) of a map is the world square [i E, (i + 1) E) x [j E, (j + 1) E), E =
// kTileCells cells of the map's native resolution, fetched as one PNG (GetMap MAP_FORMAT_PNG over that region,
// unknown cells grey 205). Which tiles hold anything is read from a coarse raster of the map (kListingFactor
// native cells a side per cell), so the page asks only for tiles with data.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mapping/grid_raster.h"

namespace fleetslam::web {

inline constexpr int kTileCells = 256;
inline constexpr int kListingFactor = 16;  // divides kTileCells: a coarse cell lies in one tile

struct TileIndex {
  int64_t i = 0;  // along x
  int64_t j = 0;  // along y
  bool operator==(const TileIndex& o) const { return i == o.i && j == o.j; }
  bool operator<(const TileIndex& o) const { return i != o.i ? i < o.i : j < o.j; }
};

double TileEdgeM(double resolution_m);
WorldRegion TileRegion(const TileIndex& tile, double resolution_m);
// The tiles that hold a known cell of `coarse` (any raster of the map; cells assigned by their centre), sorted.
std::vector<TileIndex> TilesWithData(const GridRaster& coarse, double resolution_m);

}  // namespace fleetslam::web
