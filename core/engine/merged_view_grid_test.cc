#include "core/engine/merged_view_grid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// A 10 x 10 window of 0.2 m cells from world cell (min_x, min_y), unknown but for `cells` (i, j, log-odds).
LiveGridWindow Window(int64_t min_x, int64_t min_y, const std::vector<std::tuple<int, int, float>>& cells) {
  LiveGridWindow w;
  w.resolution_m = 0.2;
  w.min = {min_x, min_y};
  w.size_cells = 10;
  w.log_odds.assign(100, 0.0f);
  for (const auto& [i, j, l] : cells) w.log_odds[static_cast<std::size_t>(j * 10 + i)] = l;
  return w;
}

// The output cell holding ego-frame point p.
uint8_t At(const GridRaster& r, const Eigen::Vector2d& p_ego_m) {
  const auto col = static_cast<uint32_t>(std::floor((p_ego_m.x() - r.origin_x_m) / r.resolution_m));
  const auto row = static_cast<uint32_t>(std::floor((p_ego_m.y() - r.origin_y_m) / r.resolution_m));
  return r.at(col, row);
}

uint8_t Percent(double log_odds) {
  return static_cast<uint8_t>(std::lround(100.0 * (1.0 - 1.0 / (1.0 + std::exp(log_odds)))));
}

TEST(MergedViewGridTest, TheSquareIsCentredOnTheEgoAndUnknownWhereNoGridIs) {
  const GridRaster r = FuseLiveGrids({}, Rigid2d::Identity(), 10.0, LiveGridOptions{});
  EXPECT_EQ(r.width, 100u);
  EXPECT_EQ(r.height, 100u);
  EXPECT_DOUBLE_EQ(r.origin_x_m, -10.0);
  EXPECT_DOUBLE_EQ(r.origin_y_m, -10.0);
  for (uint8_t c : r.cells) ASSERT_EQ(c, kUnknownCell);
}

// The ego at (5, 3) heading north (90 deg): a world point (5, 4.1), 1.1 m north of it, is 1.1 m ahead in the ego
// frame; a point 1.1 m east of the ego is 1.1 m to its right.
TEST(MergedViewGridTest, CellsLandWhereTheEgoSeesThem) {
  const Rigid2d T_world_ego({5.0, 3.0}, 0.5 * kPi);
  // World cell (25, 20) holds (5.0-5.2, 4.0-4.2); (30, 15) holds (6.0-6.2, 3.0-3.2).
  const LiveGridWindow w = Window(22, 12, {{3, 8, 2.0f}, {8, 3, -1.5f}});
  const GridRaster r = FuseLiveGrids({{&w, Rigid2d::Identity()}}, T_world_ego, 10.0, LiveGridOptions{});
  EXPECT_EQ(At(r, {1.1, -0.1}), Percent(2.0));   // world (5.1, 4.1)
  EXPECT_EQ(At(r, {0.1, -1.1}), Percent(-1.5));  // world (6.1, 3.1)
  EXPECT_EQ(At(r, {1.1, 0.3}), kUnknownCell);    // world (4.7, 4.1): inside the window, nothing seen
  EXPECT_EQ(At(r, {-5.0, -5.0}), kUnknownCell);  // outside the window
}

// The grid's own frame (the continuous frame) sits 1 m east of the world's: its cell (25, 20) is world (6.1, 4.1).
TEST(MergedViewGridTest, TheGridsFrameIsPlacedInTheWorld) {
  const LiveGridWindow w = Window(22, 12, {{3, 8, 2.0f}});
  const GridRaster r = FuseLiveGrids({{&w, Rigid2d({1.0, 0.0}, 0.0)}}, Rigid2d::Identity(), 10.0, LiveGridOptions{});
  EXPECT_EQ(At(r, {6.1, 4.1}), Percent(2.0));
  EXPECT_EQ(At(r, {5.1, 4.1}), kUnknownCell);
}

// Two observers: log-odds add (1 + 1 = 2: 88 %); opposite evidence cancels to a known 50 %; the sum is clamped
// (3 + 3 = 6 -> 4: 98 %); a cell only one grid knows keeps its value.
TEST(MergedViewGridTest, LogOddsOfTheGridsAddAndAreClamped) {
  const LiveGridWindow a = Window(0, 0, {{1, 1, 1.0f}, {2, 2, 1.0f}, {3, 3, 3.0f}, {4, 4, -0.8f}});
  const LiveGridWindow b = Window(0, 0, {{1, 1, 1.0f}, {2, 2, -1.0f}, {3, 3, 3.0f}, {4, 4, 0.01f}});
  LiveGridOptions options;
  options.max_log_odds = 4.0f;
  const GridRaster r =
      FuseLiveGrids({{&a, Rigid2d::Identity()}, {&b, Rigid2d::Identity()}}, Rigid2d::Identity(), 5.0, options);
  EXPECT_EQ(At(r, {0.3, 0.3}), 88);
  EXPECT_EQ(At(r, {0.5, 0.5}), 50);
  EXPECT_EQ(At(r, {0.7, 0.7}), Percent(4.0));
  EXPECT_EQ(At(r, {0.9, 0.9}), Percent(-0.8));  // b's 0.01 is below the known threshold
  EXPECT_EQ(At(r, {1.1, 1.1}), kUnknownCell);
}

}  // namespace
}  // namespace fleetslam
