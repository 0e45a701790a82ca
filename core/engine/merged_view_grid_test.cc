#include "core/engine/merged_view_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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

// Against the definition, cell by cell (the centre taken into each grid, floored, looked up; log-odds summed),
// for grids at arbitrary poses: the fast row stepping must give the same picture. A sample exactly on a cell
// edge may fall either side, so a handful of cells may differ.
TEST(MergedViewGridTest, MatchesTheCellByCellDefinitionAtArbitraryPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi), offset(-30.0, 30.0);
  std::uniform_real_distribution<float> l(-3.0f, 3.0f);
  std::vector<LiveGridWindow> windows(3);
  std::vector<PlacedLiveGrid> grids;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    LiveGridWindow& w = windows[k];
    w.resolution_m = 0.2;
    w.min = {static_cast<int64_t>(offset(rng) / 0.2) - 100, static_cast<int64_t>(offset(rng) / 0.2) - 100};
    w.size_cells = 200;
    w.log_odds.resize(200 * 200);
    for (float& v : w.log_odds) v = rng() % 3 == 0 ? l(rng) : 0.0f;
    grids.push_back({&w, Rigid2d({offset(rng), offset(rng)}, angle(rng))});
  }
  const Rigid2d T_world_ego({offset(rng), offset(rng)}, angle(rng));
  LiveGridOptions options;
  const GridRaster fused = FuseLiveGrids(grids, T_world_ego, 40.0, options);
  std::size_t differ = 0, known = 0;
  for (uint32_t row = 0; row < fused.height; ++row) {
    for (uint32_t col = 0; col < fused.width; ++col) {
      const Eigen::Vector2d p_ego(fused.origin_x_m + (col + 0.5) * 0.2, fused.origin_y_m + (row + 0.5) * 0.2);
      float sum = 0.0f;
      bool any = false;
      for (const PlacedLiveGrid& g : grids) {
        const Eigen::Vector2d q = g.T_world_grid.inverse() * (T_world_ego * p_ego) / 0.2;
        const int64_t i = static_cast<int64_t>(std::floor(q.x())) - g.window->min.x;
        const int64_t j = static_cast<int64_t>(std::floor(q.y())) - g.window->min.y;
        if (i < 0 || j < 0 || i >= 200 || j >= 200) continue;
        const float v = g.window->at(static_cast<int>(i), static_cast<int>(j));
        if (std::abs(v) < 0.05f) continue;
        sum += v;
        any = true;
      }
      const uint8_t expected =
          any ? Percent(std::clamp(sum, options.min_log_odds, options.max_log_odds)) : kUnknownCell;
      known += any ? 1 : 0;
      differ += fused.at(col, row) != expected ? 1 : 0;
    }
  }
  EXPECT_GT(known, 20000u);
  EXPECT_LE(differ, 20u) << "of " << fused.width * fused.height;
}

}  // namespace
}  // namespace fleetslam
