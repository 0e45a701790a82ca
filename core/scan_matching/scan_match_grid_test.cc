#include "core/scan_matching/scan_match_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fleetslam {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(ScanMatchGridTest, CopiesValuesAndPadsWithUnknown) {
  // 3 x 2 cells of 0.5 m from (10, -2).
  const std::vector<float> values = {0.9f, kNaN, 0.2f, 0.3f, 0.4f, 0.5f};
  ScanMatchGridOptions o;
  o.unknown_probability = 0.1;
  const auto grid = ScanMatchGrid::FromProbabilities(0.5, {10.0, -2.0}, 3, 2, values, o);
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  const auto value_at = [&](double x, double y) { return grid->Value(grid->CellX(x), grid->CellY(y)); };
  EXPECT_FLOAT_EQ(value_at(10.25, -1.75), 0.9f);
  EXPECT_FLOAT_EQ(value_at(10.75, -1.75), 0.1f);  // NaN: unknown
  EXPECT_FLOAT_EQ(value_at(11.25, -1.75), 0.2f);
  EXPECT_FLOAT_EQ(value_at(11.25, -1.25), 0.5f);
  EXPECT_FLOAT_EQ(value_at(9.9, -1.75), 0.1f);   // padding
  EXPECT_FLOAT_EQ(value_at(-50.0, 70.0), 0.1f);  // far outside
  EXPECT_GE(grid->width(), 3 + 4);               // at least 2 cells of padding on each side
  EXPECT_FLOAT_EQ(grid->Value(0, 0), 0.1f);
  EXPECT_FLOAT_EQ(grid->Value(grid->width() - 1, grid->height() - 1), 0.1f);
}

TEST(ScanMatchGridTest, FromProbabilityGridKeepsCellsInPlace) {
  ProbabilityGridOptions po;
  po.resolution_m = 0.2;
  ProbabilityGrid pg(po);
  const CellIndex c = pg.CellOf({-3.3, 7.1});
  pg.AddLogOdds(c, 2.0f);
  pg.AddLogOdds(pg.CellOf({1.0, 1.0}), -1.0f);
  const auto grid = ScanMatchGrid::FromProbabilityGrid(pg, std::nullopt, ScanMatchGridOptions{});
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  const Eigen::Vector2d center = pg.CellCenter(c);
  EXPECT_NEAR(grid->Value(grid->CellX(center.x()), grid->CellY(center.y())), *pg.Probability(c), 1e-6);
  EXPECT_NEAR(grid->Value(grid->CellX(1.1), grid->CellY(1.1)), *pg.Probability(pg.CellOf({1.0, 1.0})), 1e-6);
  EXPECT_FLOAT_EQ(grid->Value(grid->CellX(0.5), grid->CellY(3.0)), 0.1f);  // never observed
}

TEST(ScanMatchGridTest, GaussianBlurSpreadsAnImpulseWithTheGivenSigma) {
  const int n = 41;
  std::vector<float> values(n * n, 0.0f);
  values[20 * n + 20] = 1.0f;
  ScanMatchGridOptions o;
  o.unknown_probability = 0.0;
  o.smoothing_sigma_m = 0.3;
  const auto grid = ScanMatchGrid::FromProbabilities(0.1, {0.0, 0.0}, n, n, values, o);
  ASSERT_TRUE(grid.ok());
  double sum = 0.0, var_x = 0.0;
  const Eigen::Vector2d center(2.05, 2.05);
  for (int iy = 0; iy < grid->height(); ++iy) {
    for (int ix = 0; ix < grid->width(); ++ix) {
      const double v = grid->Value(ix, iy);
      const double x = grid->origin_m().x() + (ix + 0.5) * 0.1 - center.x();
      sum += v;
      var_x += v * x * x;
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-5);                      // normalised kernel: mass preserved
  EXPECT_NEAR(std::sqrt(var_x / sum), 0.3, 0.01);   // truncated at 3 sigma
  const float peak = grid->Value(grid->CellX(center.x()), grid->CellY(center.y()));
  EXPECT_LT(peak, 0.2f);
  EXPECT_FLOAT_EQ(grid->Value(grid->CellX(center.x() + 0.1), grid->CellY(center.y())),
                  grid->Value(grid->CellX(center.x() - 0.1), grid->CellY(center.y())));
}

TEST(ScanMatchGridTest, BlurOfAConstantIsTheConstant) {
  ScanMatchGridOptions o;
  o.unknown_probability = 0.4;
  o.smoothing_sigma_m = 0.5;
  const auto grid = ScanMatchGrid::FromProbabilities(0.1, {0.0, 0.0}, 10, 10, std::vector<float>(100, kNaN), o);
  ASSERT_TRUE(grid.ok());
  EXPECT_NEAR(grid->Value(20, 20), 0.4f, 1e-6);
}

TEST(ScanMatchGridTest, RejectsBadInputNamingTheField) {
  ScanMatchGridOptions bad;
  bad.unknown_probability = 1.5;
  auto r = ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 1, 1, {0.5f}, bad);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("unknown_probability"), std::string::npos);

  bad = ScanMatchGridOptions{};
  bad.smoothing_sigma_m = -1.0;
  r = ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 1, 1, {0.5f}, bad);
  EXPECT_NE(r.status().message().find("smoothing_sigma_m"), std::string::npos);

  r = ScanMatchGrid::FromProbabilities(0.0, {0, 0}, 1, 1, {0.5f}, ScanMatchGridOptions{});
  EXPECT_NE(r.status().message().find("resolution_m"), std::string::npos);
  r = ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 2, 1, {0.5f}, ScanMatchGridOptions{});
  EXPECT_NE(r.status().message().find("probabilities"), std::string::npos);
  r = ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 1, 1, {1.5f}, ScanMatchGridOptions{});
  EXPECT_NE(r.status().message().find("probabilities[0]"), std::string::npos);

  ProbabilityGrid empty(ProbabilityGridOptions{});
  r = ScanMatchGrid::FromProbabilityGrid(empty, std::nullopt, ScanMatchGridOptions{});
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  ScanMatchGridOptions small;
  small.max_cells = 100;
  r = ScanMatchGrid::FromProbabilityGrid(empty, CellBounds{{0, 0}, {99, 99}}, small);
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  r = ScanMatchGrid::FromProbabilityGrid(empty, CellBounds{{5, 0}, {0, 3}}, ScanMatchGridOptions{});
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace fleetslam
