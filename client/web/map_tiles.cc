#include "client/web/map_tiles.h"

#include <cmath>
#include <set>

namespace fleetslam::web {

double TileEdgeM(double resolution_m) { return kTileCells * resolution_m; }

WorldRegion TileRegion(const TileIndex& tile, double resolution_m) {
  const double edge = TileEdgeM(resolution_m);
  return {static_cast<double>(tile.i) * edge, static_cast<double>(tile.j) * edge,
          static_cast<double>(tile.i + 1) * edge, static_cast<double>(tile.j + 1) * edge};
}

std::vector<TileIndex> TilesWithData(const GridRaster& coarse, double resolution_m) {
  const double edge = TileEdgeM(resolution_m);
  std::set<TileIndex> tiles;
  for (uint32_t row = 0; row < coarse.height; ++row) {
    for (uint32_t col = 0; col < coarse.width; ++col) {
      if (coarse.at(col, row) == kUnknownCell) continue;
      const double x = coarse.origin_x_m + (col + 0.5) * coarse.resolution_m;
      const double y = coarse.origin_y_m + (row + 0.5) * coarse.resolution_m;
      tiles.insert({static_cast<int64_t>(std::floor(x / edge)), static_cast<int64_t>(std::floor(y / edge))});
    }
  }
  return {tiles.begin(), tiles.end()};
}

}  // namespace fleetslam::web
