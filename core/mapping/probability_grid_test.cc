#include "core/mapping/probability_grid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(ProbabilityGridTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<ProbabilityGridOptions>({
      FLEETSLAM_SPOIL(resolution_m, 0.0),
      FLEETSLAM_SPOIL(tile_size_cells, 0),
      FLEETSLAM_SPOIL(tile_size_cells, 8192),
      FLEETSLAM_SPOIL(min_log_odds, 0.0f),  // no cell could be free
      FLEETSLAM_SPOIL(max_log_odds, -1.0f),
  });
}

TEST(ProbabilityGridTest, UnknownUntilUpdated) {
  ProbabilityGrid grid(ProbabilityGridOptions{});
  EXPECT_FALSE(grid.Probability({3, 4}).has_value());
  EXPECT_FALSE(grid.KnownBounds().has_value());
  EXPECT_EQ(grid.tile_count(), 0u);
}

TEST(ProbabilityGridTest, BinaryBayesUpdateMatchesSeed003Eq44And45) {
  ProbabilityGrid grid(ProbabilityGridOptions{});
  const CellIndex c{-7, 12};
  grid.AddLogOdds(c, ProbabilityToLogOdds(0.7));
  grid.AddLogOdds(c, ProbabilityToLogOdds(0.7));
  // Two updates of 0.7 from the 0.5 prior: odds 0.7/0.3 squared.
  const double odds = (0.7 / 0.3) * (0.7 / 0.3);
  EXPECT_NEAR(*grid.Probability(c), odds / (1.0 + odds), 1e-6);
  grid.AddLogOdds(c, ProbabilityToLogOdds(0.3));
  EXPECT_NEAR(*grid.Probability(c), 0.7, 1e-6);
}

TEST(ProbabilityGridTest, ClampsLogOdds) {
  ProbabilityGridOptions o;
  o.max_log_odds = 2.0f;
  ProbabilityGrid grid(o);
  for (int i = 0; i < 100; ++i) grid.AddLogOdds({0, 0}, 1.0f);
  EXPECT_FLOAT_EQ(*grid.LogOdds({0, 0}), 2.0f);
}

TEST(ProbabilityGridTest, CellsAndTilesCoverNegativeCoordinates) {
  ProbabilityGridOptions o;
  o.resolution_m = 0.5;
  o.tile_size_cells = 16;
  ProbabilityGrid grid(o);
  const CellIndex c = grid.CellOf({-0.1, -8.2});
  EXPECT_EQ(c.x, -1);
  EXPECT_EQ(c.y, -17);
  grid.AddLogOdds(c, 0.5f);
  grid.AddLogOdds(grid.CellOf({20.0, 1.0}), 0.5f);
  EXPECT_EQ(grid.tile_count(), 2u);
  const auto b = grid.KnownBounds();
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->min.x, -16);
  EXPECT_EQ(b->min.y, -32);
  EXPECT_EQ(b->max.x, 47);
  EXPECT_EQ(b->max.y, 15);
  EXPECT_NEAR(grid.CellCenter(c).x(), -0.25, 1e-12);
}

}  // namespace
}  // namespace fleetslam
