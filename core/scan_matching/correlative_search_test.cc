#include "core/scan_matching/internal/correlative_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace fleetslam {
namespace scan_matching_internal {
namespace {

ScanMatchGrid RandomGrid(std::mt19937* rng, int width, int height) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> values(static_cast<std::size_t>(width * height));
  for (float& v : values) v = u(*rng) < 0.1f ? std::numeric_limits<float>::quiet_NaN() : u(*rng);
  return ScanMatchGrid::FromProbabilities(0.1, {-1.0, 2.0}, width, height, values, ScanMatchGridOptions{}).value();
}

TEST(MaxPoolGridTest, EqualsTheBruteForceWindowMax) {
  std::mt19937 rng(3);
  const ScanMatchGrid grid = RandomGrid(&rng, 13, 9);
  for (int w : {1, 2, 3, 4, 5, 8, 16, 32}) {
    const MaxPoolGrid pooled(grid, w);
    for (int iy = -w - 2; iy < grid.height() + 2; ++iy) {
      for (int ix = -w - 2; ix < grid.width() + 2; ++ix) {
        float expected = -1.0f;
        for (int y = iy; y < iy + w; ++y) {
          for (int x = ix; x < ix + w; ++x) expected = std::max(expected, grid.Value(x, y));
        }
        ASSERT_EQ(pooled.Value(ix, iy), expected) << "w " << w << " at " << ix << ", " << iy;
      }
    }
  }
}

TEST(MaxPoolGridTest, DoubledEqualsTheDirectComputation) {
  std::mt19937 rng(6);
  const ScanMatchGrid grid = RandomGrid(&rng, 21, 11);
  MaxPoolGrid level(grid, 1);
  for (int w = 2; w <= 64; w *= 2) {
    level = MaxPoolGrid::Doubled(level);
    const MaxPoolGrid direct(grid, w);
    ASSERT_EQ(level.window_cells(), w);
    for (int iy = -w - 2; iy < grid.height() + 2; ++iy) {
      for (int ix = -w - 2; ix < grid.width() + 2; ++ix) ASSERT_EQ(level.Value(ix, iy), direct.Value(ix, iy));
    }
  }
}

TEST(MaxPoolGridTest, MapValuesAppliesToCellsAndUnknown) {
  std::mt19937 rng(4);
  const ScanMatchGrid grid = RandomGrid(&rng, 5, 5);
  MaxPoolGrid g(grid, 1);
  g.MapValues([](float v) { return 2.0f * v; });
  EXPECT_FLOAT_EQ(g.Value(3, 4), 2.0f * grid.Value(3, 4));
  EXPECT_FLOAT_EQ(g.Value(-100, 4), 2.0f * grid.unknown_probability());
}

TEST(SearchSpaceTest, AngularStepMovesTheFarthestPointByAtMostOneCell) {
  for (double range : {1.0, 10.0, 80.0}) {
    const SearchSpace s = MakeSearchSpace(0.1, range, 1.0, 0.5);
    const double chord = 2.0 * range * std::sin(0.5 * s.angular_step_rad);
    EXPECT_LE(chord, 0.1 + 1e-9);
    EXPECT_GT(chord, 0.099);
    EXPECT_GE(s.angle_steps * s.angular_step_rad, 0.5 - 1e-9);
    EXPECT_EQ(s.linear_cells, 10);
  }
  // A tiny scan cannot step more than the window; no angular window: one yaw.
  EXPECT_DOUBLE_EQ(MakeSearchSpace(0.1, 0.01, 0.0, 0.2).angular_step_rad, 0.2);
  EXPECT_EQ(MakeSearchSpace(0.1, 10.0, 0.0, 0.0).angle_steps, 0);
}

TEST(ScoreCandidateTest, MaxPooledScoresBoundTheScoresBelow) {
  std::mt19937 rng(5);
  const ScanMatchGrid grid = RandomGrid(&rng, 40, 40);
  const MaxPoolGrid fine(grid, 1), coarse(grid, 4);
  ScanPointCloud scan;
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 50; ++i) scan.points_scan_m.push_back({u(rng), u(rng)});
  const ScanWeights weights(scan);
  const DiscreteScan d = DiscretizeScan(CellGeometry(grid), scan, Rigid2d({1.0, 4.0}, 0.3), 0.0);
  for (int cy = -8; cy <= 8; cy += 4) {
    for (int cx = -8; cx <= 8; cx += 4) {
      const double bound = ScoreCandidate(coarse, d, weights, cx, cy);
      for (int dy = cy; dy < cy + 4; ++dy) {
        for (int dx = cx; dx < cx + 4; ++dx) EXPECT_GE(bound, ScoreCandidate(fine, d, weights, dx, dy));
      }
    }
  }
}

TEST(CandidateOrderTest, HigherScoreThenNearestTheGuess) {
  EXPECT_TRUE(IsBetter({5, 5, 5, 0.6}, {0, 0, 0, 0.5}));
  EXPECT_TRUE(IsBetter({0, 1, 0, 0.5}, {1, 0, 0, 0.5}));
  EXPECT_TRUE(IsBetter({1, 1, 0, 0.5}, {1, 1, 1, 0.5}));
  EXPECT_FALSE(IsBetter({1, 1, 0, 0.5}, {1, 1, 0, 0.5}));
  EXPECT_TRUE(IsBetter({-1, 0, 0, 0.5}, {1, 0, 0, 0.5}));
}

}  // namespace
}  // namespace scan_matching_internal
}  // namespace fleetslam
