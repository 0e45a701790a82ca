#include "client/web/map_tiles.h"

#include <gtest/gtest.h>

namespace fleetslam::web {
namespace {

TEST(MapTilesTest, TileRegionIsTileCellsOfTheResolution) {
  const WorldRegion r = TileRegion({-1, 2}, 0.2);
  EXPECT_DOUBLE_EQ(TileEdgeM(0.2), 51.2);
  EXPECT_DOUBLE_EQ(r.min_x_m, -51.2);
  EXPECT_DOUBLE_EQ(r.max_x_m, 0.0);
  EXPECT_DOUBLE_EQ(r.min_y_m, 102.4);
  EXPECT_DOUBLE_EQ(r.max_y_m, 153.6);
}

TEST(MapTilesTest, OnlyTilesWithKnownCells) {
  // A coarse raster of 3.2 m cells (0.2 m native x 16) from (-6.4, -3.2): 40 x 2 cells, so it spans x in
  // [-6.4, 121.6), tiles -1, 0, 1 and 2 along x and -1, 0 along y.
  GridRaster coarse;
  coarse.resolution_m = 3.2;
  coarse.origin_x_m = -6.4;
  coarse.origin_y_m = -3.2;
  coarse.width = 40;
  coarse.height = 2;
  coarse.cells.assign(80, kUnknownCell);
  coarse.cells[0] = 0;          // (-4.8, -1.6): tile (-1, -1), free space counts as known
  coarse.cells[40 + 20] = 100;  // (59.2, 1.6): tile (1, 0)
  coarse.cells[40 + 21] = 100;  // same tile
  const std::vector<TileIndex> tiles = TilesWithData(coarse, 0.2);
  ASSERT_EQ(tiles.size(), 2u);
  EXPECT_EQ(tiles[0], (TileIndex{-1, -1}));
  EXPECT_EQ(tiles[1], (TileIndex{1, 0}));
}

TEST(MapTilesTest, NoKnownCellsNoTiles) {
  GridRaster coarse;
  coarse.resolution_m = 3.2;
  coarse.width = 4;
  coarse.height = 4;
  coarse.cells.assign(16, kUnknownCell);
  EXPECT_TRUE(TilesWithData(coarse, 0.2).empty());
}

}  // namespace
}  // namespace fleetslam::web
