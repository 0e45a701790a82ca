#include "core/mapping/ray_insertion.h"

#include <gtest/gtest.h>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(RayInsertionTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<RayInsertionOptions>({
      FLEETSLAM_SPOIL(p_hit, 0.5),  // a hit would say nothing
      FLEETSLAM_SPOIL(p_hit, 1.0),  // infinite log-odds
      FLEETSLAM_SPOIL(p_free, 0.5),
      FLEETSLAM_SPOIL(p_free, 0.0),
      FLEETSLAM_SPOIL(min_range_sigma_m, -0.1),
      FLEETSLAM_SPOIL(max_free_ray_m, -1.0),
      FLEETSLAM_SPOIL(stop_free_at_probability, 1.5),
  });
}

TEST(RayInsertionTest, FreeAlongTheRayOccupiedAtTheHit) {
  ProbabilityGridOptions o;
  o.resolution_m = 0.1;
  ProbabilityGrid grid(o);
  RayInsertionOptions ins;
  const Ray ray{{0.05, 0.05}, {10.05, 0.05}, 0.1};
  for (int i = 0; i < 5; ++i) InsertRays({ray}, ins, &grid);
  EXPECT_GT(*grid.Probability(grid.CellOf({10.05, 0.05})), 0.9);
  EXPECT_LT(*grid.Probability(grid.CellOf({5.0, 0.05})), 0.4);
  EXPECT_LT(*grid.Probability(grid.CellOf({0.5, 0.05})), 0.4);
  // Beyond the detection's uncertainty nothing is known.
  EXPECT_FALSE(grid.Probability(grid.CellOf({11.5, 0.05})).has_value());
  // Off the ray nothing is known either.
  EXPECT_FALSE(grid.Probability(grid.CellOf({5.0, 1.0})).has_value());
}

// A wall seen several times at 5 m, then a detection at 10 m through it (a ghost): the ray does not clear the
// wall or the space behind it; with stop_free_at_probability 0 it clears both.
TEST(RayInsertionTest, RaysDoNotClearPastAConfidentlyOccupiedCell) {
  ProbabilityGridOptions o;
  o.resolution_m = 0.1;
  const Ray wall{{0.05, 0.05}, {5.05, 0.05}, 0.1};
  const Ray ghost{{0.05, 0.05}, {10.05, 0.05}, 0.1};
  for (const double stop : {0.8, 0.0}) {
    ProbabilityGrid grid(o);
    RayInsertionOptions ins;
    ins.stop_free_at_probability = stop;
    for (int i = 0; i < 3; ++i) InsertRays({wall}, ins, &grid);
    const double wall_before = *grid.Probability(grid.CellOf({5.05, 0.05}));
    ASSERT_GT(wall_before, 0.8);
    for (int i = 0; i < 5; ++i) InsertRays({ghost}, ins, &grid);
    const auto behind = grid.Probability(grid.CellOf({7.5, 0.05}));
    if (stop > 0.0) {
      EXPECT_DOUBLE_EQ(*grid.Probability(grid.CellOf({5.05, 0.05})), wall_before);
      EXPECT_FALSE(behind.has_value());                                 // never cleared: still unknown
      EXPECT_LT(*grid.Probability(grid.CellOf({2.5, 0.05})), 0.4);     // in front of the wall: free
      EXPECT_GT(*grid.Probability(grid.CellOf({10.05, 0.05})), 0.9);   // the detection's hit is kept
    } else {
      EXPECT_LT(*grid.Probability(grid.CellOf({5.05, 0.05})), wall_before);
      ASSERT_TRUE(behind.has_value());
      EXPECT_LT(*behind, 0.4);
    }
  }
}

TEST(RayInsertionTest, RangeUncertaintyWidensTheOccupiedBand) {
  ProbabilityGridOptions o;
  o.resolution_m = 0.1;
  ProbabilityGrid narrow(o), wide(o);
  RayInsertionOptions ins;
  ins.min_range_sigma_m = 0.0;
  InsertRays({Ray{{0.05, 0.05}, {20.05, 0.05}, 0.1}}, ins, &narrow);
  InsertRays({Ray{{0.05, 0.05}, {20.05, 0.05}, 1.0}}, ins, &wide);
  const CellIndex near_hit = narrow.CellOf({19.45, 0.05});
  EXPECT_LT(*narrow.Probability(near_hit), 0.5);
  EXPECT_GT(*wide.Probability(near_hit), 0.5);
}

TEST(RayInsertionTest, ReportsTouchedBounds) {
  ProbabilityGrid grid(ProbabilityGridOptions{});
  const auto b = InsertRays({Ray{{1.0, 1.0}, {1.0, 5.0}, 0.2}}, RayInsertionOptions{}, &grid);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->min.y, grid.CellOf({1.0, 1.0}).y);
  EXPECT_GE(b->max.y, grid.CellOf({1.0, 5.0}).y);
  EXPECT_FALSE(InsertRays({}, RayInsertionOptions{}, &grid).has_value());
}

}  // namespace
}  // namespace fleetslam
