#include "core/eval/map_metrics.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

// A 10 m x 10 m map at 0.5 m, all known free, with a wall along y = 5.
GridRaster FreeMap() {
  GridRaster r;
  r.resolution_m = 0.5;
  r.width = 20;
  r.height = 20;
  r.cells.assign(400, 0);
  return r;
}

std::vector<Eigen::Vector2d> Wall() {
  std::vector<Eigen::Vector2d> pts;
  SampleSegment({0.0, 5.25}, {9.99, 5.25}, 0.25, &pts);
  return pts;
}

TEST(MapMetricsTest, PerfectMapScoresOne) {
  auto map = FreeMap();
  for (uint32_t x = 0; x < 20; ++x) map.cells[10 * 20 + x] = 90;
  const auto m = EvaluateMap(map, Wall(), {});
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->precision, 1.0);
  EXPECT_DOUBLE_EQ(m->recall, 1.0);
  EXPECT_DOUBLE_EQ(m->f1, 1.0);
}

TEST(MapMetricsTest, HalfTheWallAndOneFalseObstacle) {
  auto map = FreeMap();
  for (uint32_t x = 0; x < 10; ++x) map.cells[10 * 20 + x] = 90;  // wall cells x 0..9 of 20
  map.cells[2 * 20 + 15] = 80;                                     // an obstacle far from any wall
  MapMetricsOptions o;
  o.tolerance_m = 0.0;
  const auto m = EvaluateMap(map, Wall(), o);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->precision, 10.0 / 11.0, 1e-12);
  EXPECT_NEAR(m->recall, 10.0 / 20.0, 1e-12);
}

TEST(MapMetricsTest, ToleranceForgivesOneCellOffsetAndUnseenWallIsExcluded) {
  auto map = FreeMap();
  for (uint32_t x = 0; x < 20; ++x) map.cells[11 * 20 + x] = 90;  // one cell north of the wall
  for (uint32_t x = 10; x < 20; ++x) {
    for (uint32_t y = 0; y < 20; ++y) {
      if (y != 11) map.cells[y * 20 + x] = kUnknownCell;  // the east half never observed except the row
    }
  }
  MapMetricsOptions strict;
  strict.tolerance_m = 0.0;
  EXPECT_DOUBLE_EQ(EvaluateMap(map, Wall(), strict)->precision, 0.0);
  const auto m = EvaluateMap(map, Wall(), {});  // 0.5 m = one cell
  EXPECT_DOUBLE_EQ(m->precision, 1.0);
  EXPECT_DOUBLE_EQ(m->recall, 1.0);
}

}  // namespace
}  // namespace fleetslam
