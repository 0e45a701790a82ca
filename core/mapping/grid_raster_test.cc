#include "core/mapping/grid_raster.h"

#include <gtest/gtest.h>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(GridRasterTest, LimitsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<RasterLimits>({FLEETSLAM_SPOIL(max_cells, 0)});
}

ProbabilityGrid MakeGrid() {
  ProbabilityGridOptions o;
  o.resolution_m = 0.5;
  o.tile_size_cells = 8;
  ProbabilityGrid grid(o);
  grid.AddLogOdds({0, 0}, ProbabilityToLogOdds(0.9));
  grid.AddLogOdds({1, 0}, ProbabilityToLogOdds(0.2));
  return grid;
}

TEST(GridRasterTest, NativeResolutionOverARegion) {
  const ProbabilityGrid grid = MakeGrid();
  const auto r = Rasterize(grid, WorldRegion{0.0, 0.0, 1.5, 1.0}, 0.0, RasterLimits{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->width, 3u);
  EXPECT_EQ(r->height, 2u);
  EXPECT_EQ(r->at(0, 0), 90);
  EXPECT_EQ(r->at(1, 0), 20);
  EXPECT_EQ(r->at(2, 0), kUnknownCell);
  EXPECT_EQ(r->at(0, 1), kUnknownCell);
}

TEST(GridRasterTest, WholeMapAndDownsamplingKeepsTheMaximum) {
  const ProbabilityGrid grid = MakeGrid();
  const auto all = Rasterize(grid, std::nullopt, 0.0, RasterLimits{});
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->width, 8u);
  const auto coarse = Rasterize(grid, std::nullopt, 1.0, RasterLimits{});
  ASSERT_TRUE(coarse.ok());
  EXPECT_EQ(coarse->width, 4u);
  EXPECT_EQ(coarse->at(0, 0), 90);
  EXPECT_DOUBLE_EQ(coarse->resolution_m, 1.0);
}

TEST(GridRasterTest, ClearErrors) {
  const ProbabilityGrid grid = MakeGrid();
  EXPECT_EQ(Rasterize(grid, std::nullopt, 0.7, RasterLimits{}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Rasterize(grid, std::nullopt, 0.25, RasterLimits{}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Rasterize(grid, WorldRegion{1, 0, 0, 1}, 0.0, RasterLimits{}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(Rasterize(grid, WorldRegion{0, 0, 1e6, 1e6}, 0.0, RasterLimits{}).status().code(),
            StatusCode::kResourceExhausted);
  EXPECT_EQ(Rasterize(ProbabilityGrid(ProbabilityGridOptions{}), std::nullopt, 0.0, RasterLimits{}).status().code(),
            StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace fleetslam
