#include "core/mapping/live_grid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

constexpr int64_t kSecond = 1'000'000'000;

Ray RayTo(const Eigen::Vector2d& hit) { return {{0.0, 0.0}, hit, 0.1}; }

TEST(LiveGridTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<LiveGridOptions>({
      FLEETSLAM_SPOIL(resolution_m, 0.0),
      FLEETSLAM_SPOIL(size_m, 0.1),    // under 4 cells
      FLEETSLAM_SPOIL(size_m, 2000.0), // over 8192 cells
      FLEETSLAM_SPOIL(half_life_s, 0.0),
      FLEETSLAM_SPOIL(min_log_odds, 0.0f),
      FLEETSLAM_SPOIL(max_log_odds, 0.0f),
      FLEETSLAM_SPOIL(sensor.p_hit, 0.4),
  });
}

TEST(LiveGridTest, RayMarksFreeThenOccupied) {
  LiveGrid grid(LiveGridOptions{});
  grid.Update(kSecond, {0.0, 0.0}, {RayTo({10.0, 0.0})});
  EXPECT_GT(grid.Probability(grid.CellOf({10.0, 0.0})), 0.6);
  EXPECT_LT(grid.Probability(grid.CellOf({5.0, 0.0})), 0.5);
  EXPECT_DOUBLE_EQ(grid.Probability(grid.CellOf({5.0, 5.0})), 0.5);
}

TEST(LiveGridTest, ForgettingFollowsEquationSix) {
  LiveGridOptions o;
  o.half_life_s = 2.0;
  LiveGrid grid(o);
  const CellIndex hit = grid.CellOf({10.0, 0.0});
  grid.Update(kSecond, {0.0, 0.0}, {RayTo({10.0, 0.0})});
  const float l0 = grid.LogOdds(hit);
  ASSERT_GT(l0, 0.5f);
  // One half-life later, with nothing new: omega = 0.5.
  grid.Update(3 * kSecond, {0.0, 0.0}, {});
  EXPECT_NEAR(grid.LogOdds(hit), 0.5f * l0, 1e-5);
  // Another measurement: V_meas + omega * L.
  grid.Update(5 * kSecond, {0.0, 0.0}, {RayTo({10.0, 0.0})});
  EXPECT_NEAR(grid.LogOdds(hit), l0 + 0.25f * l0, 1e-4);
}

TEST(LiveGridTest, RateDoesNotChangeTheDecay) {
  LiveGridOptions o;
  o.half_life_s = 1.0;
  LiveGrid a(o), b(o);
  const CellIndex hit = a.CellOf({10.0, 0.0});
  a.Update(kSecond, {0.0, 0.0}, {RayTo({10.0, 0.0})});
  b.Update(kSecond, {0.0, 0.0}, {RayTo({10.0, 0.0})});
  a.Update(3 * kSecond, {0.0, 0.0}, {});
  for (int k = 1; k <= 20; ++k) b.Update(kSecond + k * kSecond / 10, {0.0, 0.0}, {});
  EXPECT_NEAR(a.LogOdds(hit), b.LogOdds(hit), 1e-5);
}

TEST(LiveGridTest, ScrollingKeepsWhatStaysInTheWindowAndClearsTheRest) {
  LiveGridOptions o;
  o.size_m = 40.0;
  o.half_life_s = 1e9;  // no forgetting
  LiveGrid grid(o);
  grid.Update(kSecond, {0.0, 0.0}, {RayTo({15.0, 0.0}), RayTo({-15.0, 0.0})});
  const CellIndex ahead = grid.CellOf({15.0, 0.0}), behind = grid.CellOf({-15.0, 0.0});
  const float l = grid.LogOdds(ahead);
  ASSERT_GT(l, 0.5f);
  grid.Update(2 * kSecond, {10.0, 0.0}, {});
  EXPECT_FLOAT_EQ(grid.LogOdds(ahead), l);
  EXPECT_FALSE(grid.Contains(behind));
  EXPECT_FLOAT_EQ(grid.LogOdds(behind), 0.0f);
  // The slots the old cells used now hold new, unknown cells.
  grid.Update(3 * kSecond, {-10.0, 0.0}, {});
  EXPECT_FLOAT_EQ(grid.LogOdds(behind), 0.0f);
}

TEST(LiveGridTest, RasterMatchesTheCells) {
  LiveGrid grid(LiveGridOptions{});
  grid.Update(kSecond, {0.0, 0.0}, {RayTo({10.0, 0.0})});
  const GridRaster r = grid.Raster();
  ASSERT_EQ(r.width, static_cast<uint32_t>(grid.size_cells()));
  const CellIndex hit = grid.CellOf({10.0, 0.0});
  const auto col = static_cast<uint32_t>(hit.x - grid.window().min.x), row = static_cast<uint32_t>(hit.y - grid.window().min.y);
  EXPECT_EQ(r.at(col, row), static_cast<uint8_t>(std::lround(100.0 * grid.Probability(hit))));
  EXPECT_EQ(r.at(0, 0), kUnknownCell);
}

// After scrolling the window wraps round its torus buffer: the copy must still put every cell where it is.
TEST(LiveGridTest, WindowHoldsEveryCellOfTheScrolledWindow) {
  LiveGridOptions o;
  o.size_m = 20.0;
  o.half_life_s = 1e9;
  LiveGrid grid(o);
  EXPECT_EQ(grid.Window().size_cells, 0);  // nothing yet
  grid.Update(kSecond, {0.0, 0.0}, {RayTo({8.0, 3.0})});
  grid.Update(2 * kSecond, {3.3, -2.7}, {{{3.3, -2.7}, {-5.0, -9.0}, 0.1}});
  const LiveGridWindow w = grid.Window();
  ASSERT_EQ(w.size_cells, grid.size_cells());
  EXPECT_EQ(w.min, grid.window().min);
  EXPECT_EQ(w.stamp_ns, 2 * kSecond);
  EXPECT_DOUBLE_EQ(w.resolution_m, grid.resolution_m());
  int nonzero = 0;
  for (int j = 0; j < w.size_cells; ++j) {
    for (int i = 0; i < w.size_cells; ++i) {
      const float expected = grid.LogOdds({w.min.x + i, w.min.y + j});
      ASSERT_FLOAT_EQ(w.at(i, j), expected) << i << ", " << j;
      nonzero += expected != 0.0f ? 1 : 0;
    }
  }
  EXPECT_GT(nonzero, 20);  // both rays are in it
}

}  // namespace
}  // namespace fleetslam
